// The planar baseline grasp detector — the "naive" detector that certifies an
// episode starts ungraspable. Top-down parallel-jaw grasps parameterised as
// Dex-Net does (centre, angle about the vertical, depth below the top), found on
// the observed points: both jaws must fit the stroke, both contact normals must
// lie in the friction cone, the fingers must have room to descend beside the
// object, and the fingertips must clear the table. No DDS.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "planners/gripper_facts.hpp"

namespace exg::grasping {

struct PlanarParams {
  planners::GripperFacts gripper = planners::default_gripper();
  double friction = 0.5;             // mu of the friction-cone test
  double depth_m = 0.02;             // how far below the local top the fingertips go
  double table_clearance_m = 0.004;  // fingertips at least this far above the support plane
  double width_margin_m = 0.004;     // the object must be this much narrower than the stroke
  int centres = 150;                 // candidate centres sampled from the points
  int angles = 18;                   // candidate angles in [0, pi)
  uint64_t seed = 1;
};

struct PlanarGrasp {
  Eigen::Vector3d centre;  // between the fingertips, world frame
  double angle = 0;        // closing direction (cos, sin, 0)
  double depth = 0;        // below the local top
  double width = 0;        // distance between the contacts
  double score = 0;        // antipodality in [0, 1]: 1 when both normals face the jaws
};

// Grasps on `xyz` with outward `normals` (same layout), the support plane at
// `floor_z`; best first, empty when there is none.
std::vector<PlanarGrasp> detect_planar_grasps(const std::vector<float>& xyz, const std::vector<float>& normals,
                                              double floor_z, const PlanarParams& params = {});

}  // namespace exg::grasping
