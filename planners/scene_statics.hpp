// The static scene of models/scene.xml as plain shapes: every geom that is neither
// part of the robot (the bodies under "link0") nor the free box — the table and the
// bin. The collision world and the reposer's physics model both start from it.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace exg::planners {

struct StaticGeom {
  std::string name;
  int type = 0;        // mjtGeom
  double size[3]{};    // MuJoCo's geom size
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // world frame
};

// @throws std::runtime_error when the scene cannot be loaded.
std::vector<StaticGeom> load_scene_statics(const std::string& scene_xml);

}  // namespace exg::planners
