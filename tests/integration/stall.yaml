# The demo system with a short service timeout and a manager slow to call anyone
# lost, so that a stalled component meets the executive's timeout first
# (tests/integration/faults_test.cpp), and no watchdog (watchdog.yaml has one). Perfect depth: a sensed capture takes longer,
# and the 2 s timeout is for the stalled component alone.
launch:
  - include: {file: $(dirname)/../../bringup/demo.yaml, args: {service_timeout: "2.0", heartbeat_timeout: "60.0", watchdog_timeout: "0",
                                                                depth_sensor: $(dirname)/../../bringup/params/depth_perfect.yaml}}
