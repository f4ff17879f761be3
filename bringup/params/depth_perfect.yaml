# Perfect depth: every pixel metric to the float, no holes, cameras exactly where the
# model says. For tests that need exact geometry and for comparisons against noise.
noise: off
