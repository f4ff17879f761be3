# The demo system with quick re-posing decisions, for killing its processes one by
# one in the middle of episodes (tests/integration/faults_test.cpp). Perfect depth: the
# test is of faults, and its waits assume episodes as quick as they were before the
# sensor model made clouds larger.
launch:
  - include: {file: $(dirname)/../../bringup/demo.yaml, args: {reposer_rollouts: "64",
                                                                depth_sensor: $(dirname)/../../bringup/params/depth_perfect.yaml}}
