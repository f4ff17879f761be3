#include "components/reposing/goal_flow.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace exg::reposing {

ObjectPoints object_points(const std::vector<float>& xyz, const Eigen::Isometry3d& pose, int max_points) {
  ObjectPoints out;
  const std::size_t n = xyz.size() / 3;
  if (n == 0 || max_points <= 0) return out;
  const std::size_t stride = std::max<std::size_t>(1, n / static_cast<std::size_t>(max_points));
  const Eigen::Isometry3d to_local = pose.inverse();
  for (std::size_t i = 0; i < n && out.local.size() < static_cast<std::size_t>(max_points); i += stride)
    out.local.push_back(to_local * Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]));
  return out;
}

namespace {

double mean_distance(const ObjectPoints& points, const Eigen::Isometry3d& pose, const Eigen::Isometry3d& goal) {
  double sum = 0;
  for (const auto& p : points.local) sum += (goal * p - pose * p).norm();
  return sum / static_cast<double>(points.local.size());
}

}  // namespace

Eigen::Isometry3d nearest_goal(const ObjectPoints& points, const Eigen::Isometry3d& pose, const Eigen::Isometry3d& goal) {
  // The proper symmetries of a box: identity and the half turns about its three axes.
  static const Eigen::Matrix3d kSymmetries[4] = {
      Eigen::Vector3d(1, 1, 1).asDiagonal(), Eigen::Vector3d(1, -1, -1).asDiagonal(),
      Eigen::Vector3d(-1, 1, -1).asDiagonal(), Eigen::Vector3d(-1, -1, 1).asDiagonal()};
  if (points.local.empty()) return goal;
  Eigen::Isometry3d nearest = goal;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : kSymmetries) {
    const Eigen::Isometry3d g = goal * Eigen::Isometry3d(s);
    if (const double d = mean_distance(points, pose, g); d < best) {
      best = d;
      nearest = g;
    }
  }
  return nearest;
}

double goal_flow(const ObjectPoints& points, const Eigen::Isometry3d& pose, const Eigen::Isometry3d& goal) {
  if (points.local.empty()) return 0;
  return mean_distance(points, pose, nearest_goal(points, pose, goal));
}

Eigen::Isometry3d goal_at(const Eigen::Isometry3d& goal, const Eigen::Isometry3d& pose) {
  Eigen::Isometry3d g = goal;
  g.translation().head<2>() = pose.translation().head<2>();
  return g;
}

}  // namespace exg::reposing

namespace exg::reposing {

Eigen::Isometry3d align_axes(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size,
                             const Eigen::Vector3d& reference_size, Eigen::Vector3d* aligned_size) {
  int perm[3] = {0, 1, 2}, best[3] = {0, 1, 2};
  double best_cost = std::numeric_limits<double>::infinity();
  do {
    double cost = 0;
    for (int i = 0; i < 3; ++i) cost += std::abs(size[perm[i]] - reference_size[i]);
    if (cost < best_cost) {
      best_cost = cost;
      std::copy(perm, perm + 3, best);
    }
  } while (std::next_permutation(perm, perm + 3));
  Eigen::Isometry3d out = pose;
  for (int i = 0; i < 3; ++i) out.linear().col(i) = pose.linear().col(best[i]);
  if (out.linear().determinant() < 0) out.linear().col(2) *= -1;
  if (aligned_size) *aligned_size = Eigen::Vector3d(size[best[0]], size[best[1]], size[best[2]]);
  return out;
}

}  // namespace exg::reposing
