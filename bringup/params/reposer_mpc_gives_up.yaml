# reposer_mpc whose model hand gives up where the arm does (40 N of contact force, or
# 4 cm behind the pushed path), a given-up push costing 5 cm of goal flow more: pushes
# the arm would report blocked are predicted and avoided. Measured worse than pressing
# on (README, "Re-posing under physics it does not know"):
#   exg eval --launch bringup/eval.yaml --launch-arg reposer_mpc_params:=params/reposer_mpc_gives_up.yaml
# (seeds 0-22: 15 of 23 grasped, against 20 with the defaults)
max_push_force_N: 40.0
give_up_lag_m: 0.04
blocked_penalty_m: 0.05
