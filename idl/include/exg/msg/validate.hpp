// Checks of what a request carries, before an algorithm sees it. Each throws
// std::invalid_argument naming the field and what was expected; a service turns
// that into an error reply and stays up. Header only, like eigen.hpp.
#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "exg/msg/types.hpp"

namespace exg::msg {

// Three 640x480 depth cameras give 0.9 M points; anything far beyond is not a scene.
constexpr std::size_t kMaxCloudPoints = 2'000'000;
// Nothing in the workspace is larger, nor lies further from the robot's base.
constexpr double kMaxExtentM = 10.0;

namespace detail {
[[noreturn]] inline void invalid(const std::string& what, const std::string& expected) {
  throw std::invalid_argument(what + " " + expected);
}
}  // namespace detail

inline void require_finite(double v, const std::string& what) {
  if (!std::isfinite(v)) detail::invalid(what, "must be finite (got " + std::to_string(v) + ")");
}

inline void require_vector(const Vector3& v, const std::string& what) {
  for (double c : {v.x, v.y, v.z})
    if (!std::isfinite(c) || std::abs(c) > kMaxExtentM)
      detail::invalid(what, "must be finite and within " + std::to_string(kMaxExtentM) + " m");
}

inline void require_pose(const Pose& p, const std::string& what) {
  require_vector(p.position, what + ".position");
  const auto& q = p.orientation;
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!std::isfinite(n) || n < 1e-6) detail::invalid(what + ".orientation", "must be a finite, non-zero quaternion");
}

inline void require_size(const Vector3& s, const std::string& what) {
  require_vector(s, what);
  if (!(s.x > 0 && s.y > 0 && s.z > 0)) detail::invalid(what, "must be positive along every axis");
}

// x y z triples. `finite_only`: false lets a sensor's NaN (no return) through.
inline void require_points(std::span<const float> xyz, const std::string& what, bool finite_only = true) {
  if (xyz.size() % 3 != 0) detail::invalid(what, "must hold x y z triples (got " + std::to_string(xyz.size()) + " floats)");
  if (xyz.size() / 3 > kMaxCloudPoints)
    detail::invalid(what, "has " + std::to_string(xyz.size() / 3) + " points; at most " +
                              std::to_string(kMaxCloudPoints) + " are taken");
  if (finite_only)
    for (float v : xyz)
      if (!std::isfinite(v)) detail::invalid(what, "must be finite (a NaN or Inf coordinate)");
}

// Normals: empty, or one finite vector per point.
inline void require_normals(std::span<const float> normals, std::span<const float> xyz, const std::string& what) {
  if (normals.empty()) return;
  if (normals.size() != xyz.size())
    detail::invalid(what, "must have one normal per point (" + std::to_string(normals.size() / 3) + " normals, " +
                              std::to_string(xyz.size() / 3) + " points)");
  for (float v : normals)
    if (!std::isfinite(v)) detail::invalid(what, "must be finite (a NaN or Inf component)");
}

inline void require_cloud(const View<PointCloud>& c, const std::string& what) {
  require_points(c.points, what + ".points", /*finite_only=*/false);
  if (!c.normals.empty() && c.normals.size() != c.points.size())
    detail::invalid(what + ".normals", "must be empty or have one normal per point");
}
inline void require_cloud(const PointCloud& c, const std::string& what) { require_cloud(Traits<PointCloud>::view(c), what); }

// An object as perception reports it: the fitted box and its point sets.
inline void require_object(const ObjectEstimate& o, const std::string& what = "object") {
  require_pose(o.box_pose, what + ".box_pose");
  require_size(o.box_size, what + ".box_size");
  require_finite(o.floor_z, what + ".floor_z");
  require_points(o.visible, what + ".visible");
  require_normals(o.visible_normals, o.visible, what + ".visible_normals");
  require_points(o.completed, what + ".completed");
  require_normals(o.completed_normals, o.completed, what + ".completed_normals");
}

template <std::size_t N>
inline void require_joints(const std::array<double, N>& q, const std::string& what) {
  for (std::size_t i = 0; i < N; ++i)
    if (!std::isfinite(q[i])) detail::invalid(what, "must be finite (joint " + std::to_string(i + 1) + ")");
}

// What every reposer needs of exg/reposer/propose's request.
inline void require_propose(const ProposeRequest& r) {
  require_object(r.object);
  require_pose(r.goal_pose, "goal_pose");
  require_joints(r.joints, "joints");
  if (r.object.completed.empty()) throw std::invalid_argument("the object has no completed surface points");
  if (!(r.push_speed > 0) || !(r.push_standoff >= 0))
    throw std::invalid_argument("push_speed must be positive and push_standoff non-negative");
}

}  // namespace exg::msg
