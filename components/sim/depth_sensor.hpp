// The depth cameras' sensor model as plain facts: how noisy a pixel is, where pixels
// go missing, how far off the calibration is. The sim makes the noise from it
// (depth_noise.hpp) and perception sets its margins from it, both from one file,
// bringup/params/depth_sensor.yaml. The defaults are an Intel RealSense D415 at
// 0.7-1.2 m; README.md ("The depth sensor") gives the sources.
#pragma once
#include <string>

namespace exg::sim {

struct DepthSensorModel {
  bool enabled = true;                     // false: perfect depth, as rendered
  // Axial noise: sigma_z = axial_noise_at_1m_m * z^2 (Intel's RMS formula, z in m).
  double axial_noise_at_1m_m = 0.00145;   // D415: subpixel 0.08 px, f 1005 px, baseline 55 mm
  double lateral_noise_px = 0.8;          // sigma of where an edge pixel samples (Nguyen et al. 2012)
  double edge_jump_m = 0.01;              // a depth step this large is an edge
  double baseline_m = 0.055;              // emitter-to-imager offset that casts the stereo shadow
  double grazing_limit_deg = 78;          // surfaces seen more obliquely return nothing
  double dropout = 0.002;                 // share of pixels missing at random
  double depth_unit_m = 0.001;            // depth is reported in these steps
  // Calibration error of each camera, drawn once per episode (sigma per axis).
  double calibration_translation_m = 0.0015;
  double calibration_rotation_deg = 0.15;

  // The axial sigma at depth z (0 when disabled).
  double axial_sigma(double z) const { return enabled ? axial_noise_at_1m_m * z * z : 0.0; }
  // Whether the cameras' clouds must be registered before they are fused.
  bool miscalibrated() const { return enabled && (calibration_translation_m > 0 || calibration_rotation_deg > 0); }
};

// Reads a sensor file (bringup/params/depth_sensor.yaml): every key is optional,
// `noise: off` gives perfect depth.
// @throws std::runtime_error naming the file and the key when it cannot be read
//         or a value is out of range.
DepthSensorModel load_depth_sensor(const std::string& path);

}  // namespace exg::sim
