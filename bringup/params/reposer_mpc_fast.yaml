# reposer_mpc with what reposer_guided measured well (README, "reposer_guided"): the
# model's hand pushing twice as fast as the executive will, and no push again that left
# the box where it was.
#   exg eval --launch bringup/eval.yaml --reposer mpc --launch-arg reposer_mpc_params:=params/reposer_mpc_fast.yaml
# (a relative path is taken from the launch file's folder)
rollout_speedup: 2.0
skip_unmoved_repeat: true
