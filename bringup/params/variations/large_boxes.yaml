# Every box has a footprint edge of 0.20-0.30 m (the default 0.10-0.25): the boxes the
# reposers miss most, and some longer than any the defaults hold.
box_size_x: [0.20, 0.30]
box_size_y: [0.20, 0.30]
