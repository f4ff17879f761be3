#include "components/sim/depth_sensor.hpp"

#include <set>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace exg::sim {

DepthSensorModel load_depth_sensor(const std::string& path) {
  YAML::Node n;
  try {
    n = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("depth sensor file " + path + ": " + e.what());
  }
  if (!n.IsMap() && !n.IsNull()) throw std::runtime_error("depth sensor file " + path + ": expected keys and values");
  static const std::set<std::string> known{"noise", "axial_noise_at_1m_m", "lateral_noise_px", "edge_jump_m",
                                           "baseline_m", "grazing_limit_deg", "dropout", "depth_unit_m",
                                           "calibration_translation_m", "calibration_rotation_deg"};
  for (const auto& kv : n) {
    const auto key = kv.first.as<std::string>();
    if (!known.count(key)) throw std::runtime_error("depth sensor file " + path + ": unknown key '" + key + "'");
  }
  DepthSensorModel m;
  auto read = [&](const char* key, double& value, double lo, double hi) {
    if (!n[key]) return;
    try {
      value = n[key].as<double>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error("depth sensor file " + path + ": '" + key + "' must be a number");
    }
    if (!(value >= lo && value <= hi))
      throw std::runtime_error("depth sensor file " + path + ": '" + key + "' = " + std::to_string(value) +
                               " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  };
  if (n["noise"]) {
    try {
      m.enabled = n["noise"].as<bool>();  // yaml-cpp reads on/off, true/false, yes/no
    } catch (const YAML::Exception&) {
      throw std::runtime_error("depth sensor file " + path + ": 'noise' must be on or off");
    }
  }
  read("axial_noise_at_1m_m", m.axial_noise_at_1m_m, 0.0, 0.1);
  read("lateral_noise_px", m.lateral_noise_px, 0.0, 10.0);
  read("edge_jump_m", m.edge_jump_m, 1e-4, 1.0);
  read("baseline_m", m.baseline_m, 0.0, 0.5);
  read("grazing_limit_deg", m.grazing_limit_deg, 1.0, 90.0);
  read("dropout", m.dropout, 0.0, 1.0);
  read("depth_unit_m", m.depth_unit_m, 0.0, 0.1);
  read("calibration_translation_m", m.calibration_translation_m, 0.0, 0.1);
  read("calibration_rotation_deg", m.calibration_rotation_deg, 0.0, 10.0);
  return m;
}

}  // namespace exg::sim
