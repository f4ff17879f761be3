# Every range of the other files at once: footprint edges 0.10-0.30 m, 0.02-0.07 m high,
# 50-400 kg/m^3, friction 0.15-0.8. What reposer_learned's policy trains on from its
# 16000th step (models/policies/README.md), and a check across all of them together.
box_size_x: [0.10, 0.30]
box_size_y: [0.10, 0.30]
box_size_z: [0.02, 0.07]
density: [50.0, 400.0]
friction: [0.15, 0.8]
