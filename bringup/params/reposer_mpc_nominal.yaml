# reposer_mpc as it was before the ensemble (2026-12): one model at the nominal physics
# whose hand never gives up, so a push the arm would abort is not predicted. The
# baseline the ensemble's figures are measured against:
#   exg eval --launch bringup/eval.yaml --launch-arg reposer_mpc_params:=params/reposer_mpc_nominal.yaml
# (a relative path is taken from the launch file's folder)
ensemble_frictions: []
ensemble_densities: []
blocked_penalty_m: 0.0
max_push_force_N: 0.0
give_up_lag_m: 0.0
