# The demo systeratep).
launch:
  - include: {file: $(dirname)/../}
