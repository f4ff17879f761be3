# A slippery table and bin: friction 0.15-0.3 (the default 0.3-0.8). Boxes slide where
# they would tip, and the reposers' nominal friction (0.55) is nearly four times too high.
friction: [0.15, 0.3]
