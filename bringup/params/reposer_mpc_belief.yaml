# reposer_mpc with a belief over its ensemble's physics (components/reposer_mpc/physics_belief.hpp):
# after each push it replays the push in every model and weighs each by how near it
# left the box to where perception then saw it; a model under a tenth as likely as the
# likeliest sits the next decision out, and the search runs in the likeliest.
#   exg eval --launch bringup/eval.yaml --launch-arg reposer_mpc_params:=params/reposer_mpc_belief.yaml
# (a relative path is taken from the launch file's folder)
belief_sigma_m: 0.02
belief_share: 0.1
