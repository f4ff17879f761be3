# reposer_mpc with plans of two pushes where one gets nowhere: when the search's best
# push leaves the box no nearer the goal and ungraspable, 48 two-push sequences (to a
# wall, then a tip against it) are searched, and the first push of the best is made.
#   exg eval --launch bringup/eval.yaml --reposer mpc --launch-arg reposer_mpc_params:=params/reposer_mpc_two_push.yaml
# (a relative path is taken from the launch file's folder)
two_push_rollouts: 48
