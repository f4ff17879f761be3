# Parameters of the demo listener (see `exg param list listener`).
log_every: 50
