# reposer_mpc deciding with its model stepped at 5 ms instead of the sim's 2 ms: rollouts
# 2.3 times cheaper, but it lost boxes in the system (README, "A cheaper model step, tried").
timestep_s: 0.005
