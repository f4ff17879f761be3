# Dense boxes: 170-400 kg/m^3 (the default 50-170). A push needs more force, so more of
# them pass the arm's 40 N limit and are given up.
density: [170.0, 400.0]
