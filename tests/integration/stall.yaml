# The demo system with a short service timeout and a manager slow to call anyone
# lost, so that a stalled component meets the executive's timeout first
# (tests/integration/faults_test.cpp).
launch:
  - include: {file: $(dirname)/../../bringup/demo.yaml, args: {service_timeout: "2.0", heartbeat_timeout: "60.0"}}
