# Dense boxes: 170-400 kg/m^3 (the default 50-170). A push needs more force, so more of
# them stall the arm (a wrist joint at its torque limit: 40-60 N at the pads) and are
# given up.
density: [170.0, 400.0]
