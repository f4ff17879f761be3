// Conversions between messages and the Eigen types the algorithm libraries use.
// Header only: exg_types itself does not depend on Eigen.
#pragma once
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "exg/msg/types.hpp"

namespace exg::msg {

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

inline Eigen::Vector3d from_msg(const msg::Vector3& v) { return {v.x, v.y, v.z}; }
inline msg::Vector3 to_msg(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace exg::msg
