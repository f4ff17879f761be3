// Whether a box rests on the bin's floor: what reposer_mpc's rollouts and
// reposer_learned's training environment both ask of the pose a push leaves. No DDS.
#pragma once
#include <cmath>

#include <Eigen/Geometry>

#include "planners/scene_facts.hpp"

namespace exg::reposing {

// The box at `X_WB` (full edge lengths `size`) has its lowest corner within 1.5 cm of
// `floor_z` and its centre inside `bin`'s walls. The table around the bin is only 1 cm
// lower than its floor, so the height alone would count a box pushed out over a wall,
// where perception no longer looks, as lying on the floor.
inline bool rests_in_bin(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& size, const planners::BinInside& bin,
                         double floor_z) {
  const Eigen::Vector3d& c = X_WB.translation();
  if (!(std::abs(c.x() - bin.center_x) < bin.half_x && std::abs(c.y() - bin.center_y) < bin.half_y)) return false;
  double low = c.z();
  for (int i = 0; i < 3; ++i) low -= std::abs(X_WB.linear()(2, i)) * size(i) / 2;
  return std::abs(low - floor_z) < 0.015;
}

}  // namespace exg::reposing
