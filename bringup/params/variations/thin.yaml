# Thin boxes: 0.02-0.03 m high (the default 0.03-0.07). Less face for the finger to push
# and a thinner side to stand on.
box_size_z: [0.02, 0.03]
