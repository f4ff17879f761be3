# The demo system with quick re-posing decisions, for killing its processes one by
# one in the middle of episodes (tests/integration/faults_test.cpp).
launch:
  - include: {file: $(dirname)/../../bringup/demo.yaml, args: {reposer_rollouts: "64"}}
