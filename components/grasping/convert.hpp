// Conversions between the grasping/pose-reasoning libraries' Eigen types and messages.
#pragma once
#include <Eigen/Geometry>

#include "exg/msg/types.hpp"

namespace exg::grasping {

inline msg::Pose to_msg(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return msg::Pose{{T.translation().x(), T.translation().y(), T.translation().z()}, {q.x(), q.y(), q.z(), q.w()}};
}

// @throws std::invalid_argument on a zero or non-finite quaternion.
inline Eigen::Isometry3d from_msg(const msg::Pose& p) {
  const Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  if (!(q.norm() > 1e-9) || !std::isfinite(q.norm())) throw std::invalid_argument("pose has an invalid quaternion");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

}  // namespace exg::grasping
