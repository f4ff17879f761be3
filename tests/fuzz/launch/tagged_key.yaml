# The demo system with quick re-pointegration/faults_test.cpp).
launch:
  - include: {file: $(dirname)/../../bringup/demo.yaml, !rgs: {reposer_budget: "0.3"}}
