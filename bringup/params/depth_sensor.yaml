# The depth cameras' sensor model, read by the sim (to make the noise) and by
# perception (to set its margins from it). The defaults are an Intel RealSense D415
# at 0.7-1.2 m; README.md ("The depth sensor") gives the sources. `noise: off` (or
# bringup/params/depth_perfect.yaml) renders perfect depth.
noise: on
axial_noise_at_1m_m: 0.00145    # axial sigma = this * z^2: subpixel 0.08 px / (f 1005 px * baseline 0.055 m)
lateral_noise_px: 0.8           # sigma of where an edge pixel samples
edge_jump_m: 0.01               # a depth step this large is an edge
baseline_m: 0.055               # casts the stereo shadow beside near edges
grazing_limit_deg: 78           # surfaces seen more obliquely return nothing
dropout: 0.002                  # pixels missing at random
depth_unit_m: 0.001             # depth quantisation
calibration_translation_m: 0.0015  # extrinsic error of each camera, per episode (sigma per axis)
calibration_rotation_deg: 0.15
