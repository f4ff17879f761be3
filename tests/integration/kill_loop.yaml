# The demo system for killing the lifecycle manager and then the executive, round
# after round (tests/integration/faults_test.cpp): each process is killed a few
# seconds after it came back, so a run of 1 s counts as having started well here,
# where the shipped files ask 10 s (five deaths in a row sooner than that and the
# launcher gives a process up: right for a crash loop, wrong for this test's kills).
# Perfect depth, as in faults.yaml.
launch:
  - include: {file: $(dirname)/../../bringup/demo.yaml, args: {respawn_window: "1.0",
                                                                depth_sensor: $(dirname)/../../bringup/params/depth_perfect.yaml}}
