#include "planners/gripper_facts.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>
#include <yaml-cpp/yaml.h>

namespace exg::planners {
namespace {

double positive(const YAML::Node& file, const std::string& path, const char* key) {
  const YAML::Node v = file[key];
  if (!v) throw std::runtime_error(path + ": " + key + " is missing");
  double x = 0;
  try {
    x = v.as<double>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(path + ": " + key + " must be a number");
  }
  if (!std::isfinite(x) || x <= 0) throw std::runtime_error(path + ": " + key + " must be a positive number");
  return x;
}

void read_pads(const std::string& robot_xml, GripperFacts& g) {
  char error[1024] = "";
  mjModel* m = mj_loadXML(robot_xml.c_str(), nullptr, error, sizeof error);
  if (!m) throw std::runtime_error("cannot load " + robot_xml + ": " + error);
  const int pad = mj_name2id(m, mjOBJ_GEOM, "left_pad");
  const int tcp = mj_name2id(m, mjOBJ_SITE, "tcp");
  if (pad < 0 || tcp < 0 || m->geom_type[pad] != mjGEOM_BOX) {
    mj_deleteModel(m);
    throw std::runtime_error(robot_xml + ": needs a box geom \"left_pad\" and a site \"tcp\"");
  }
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);  // at qpos0: fingers closed, which does not move a pad along the TCP's z
  const Eigen::Map<const Eigen::Vector3d> tcp_p(d->site_xpos + 3 * tcp), pad_p(d->geom_xpos + 3 * pad);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> tcp_R(d->site_xmat + 9 * tcp);
  g.pad_width_m = 2 * m->geom_size[3 * pad + 0];
  g.pad_thickness_m = 2 * m->geom_size[3 * pad + 1];
  g.pad_length_m = 2 * m->geom_size[3 * pad + 2];
  // To the micrometre, as the MJCF writes it: forward kinematics leaves a few ulps.
  g.pad_centre_above_tcp_m = std::round((tcp_p - pad_p).dot(tcp_R.col(2)) * 1e6) / 1e6;
  mj_deleteData(d);
  mj_deleteModel(m);
}

}  // namespace

GripperFacts load_gripper_facts(const std::string& gripper_yaml, const std::string& robot_xml) {
  YAML::Node file;
  try {
    file = YAML::LoadFile(gripper_yaml);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("gripper file " + gripper_yaml + ": " + e.what());
  }
  GripperFacts g{};
  g.stroke_m = positive(file, gripper_yaml, "stroke_m");
  g.grip_force_N = positive(file, gripper_yaml, "grip_force_N");
  g.pad_friction = positive(file, gripper_yaml, "pad_friction");
  read_pads(robot_xml, g);
  return g;
}

void require_valid(const GripperFacts& g) {
  const std::pair<const char*, double> facts[] = {
      {"stroke_m", g.stroke_m},       {"grip_force_N", g.grip_force_N},       {"pad_friction", g.pad_friction},
      {"pad_width_m", g.pad_width_m}, {"pad_thickness_m", g.pad_thickness_m}, {"pad_length_m", g.pad_length_m}};
  for (const auto& [name, value] : facts)
    if (!std::isfinite(value) || value <= 0)
      throw std::invalid_argument(std::string("gripper facts: ") + name + " must be a positive number (got " +
                                  std::to_string(value) + ")");
}

const GripperFacts& default_gripper() {
  static const GripperFacts shipped = load_gripper_facts();
  return shipped;
}

}  // namespace exg::planners
