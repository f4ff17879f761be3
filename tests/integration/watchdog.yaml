# The demo system with a quick watchdog: a component stalled (SIGSTOP) is lost after
# the 2 s heartbeat timeout and its process killed after 3 s, so that it is
# respawned and restored as a crashed one is (tests/integration/faults_test.cpp).
# Perfect depth, as in faults.yaml.
launch:
  - include: {file: $(dirname)/../../bringup/demo.yaml, args: {watchdog_timeout: "3.0",
                                                                depth_sensor: $(dirname)/../../bringup/params/depth_perfect.yaml}}
