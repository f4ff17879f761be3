# reposer_mpc without plans of two pushes (its default before 2026-12-24): one push at a
# time, even after a step that got the box no nearer the goal.
#   exg eval --launch bringup/eval.yaml --reposer mpc --launch-arg reposer_mpc_params:=params/reposer_mpc_one_push.yaml
# (a relative path is taken from the launch file's folder)
two_push_rollouts: 0
