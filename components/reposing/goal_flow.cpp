#include "components/reposing/goal_flow.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace exg::reposing {

ObjectPoints object_points(const std::vector<float>& xyz, const Eigen::Isometry3d& X_WB, int max_points) {
  ObjectPoints out;
  const std::size_t n = xyz.size() / 3;
  if (n == 0 || max_points <= 0) return out;
  const std::size_t stride = std::max<std::size_t>(1, n / static_cast<std::size_t>(max_points));
  const Eigen::Isometry3d X_BW = X_WB.inverse();
  for (std::size_t i = 0; i < n && out.local.size() < static_cast<std::size_t>(max_points); i += stride)
    out.local.push_back(X_BW * Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]));
  return out;
}

namespace {

double mean_distance(const ObjectPoints& points, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_WG) {
  double sum = 0;
  for (const auto& p_B : points.local) sum += (X_WG * p_B - X_WB * p_B).norm();
  return sum / static_cast<double>(points.local.size());
}

}  // namespace

Eigen::Isometry3d nearest_goal(const ObjectPoints& points, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_WG) {
  // The proper symmetries of a box: identity and the half turns about its three axes.
  static const Eigen::Matrix3d kSymmetries[4] = {
      Eigen::Vector3d(1, 1, 1).asDiagonal(), Eigen::Vector3d(1, -1, -1).asDiagonal(),
      Eigen::Vector3d(-1, 1, -1).asDiagonal(), Eigen::Vector3d(-1, -1, 1).asDiagonal()};
  if (points.local.empty()) return X_WG;
  Eigen::Isometry3d nearest = X_WG;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& R_GS : kSymmetries) {
    const Eigen::Isometry3d X_WS = X_WG * Eigen::Isometry3d(R_GS);  // the goal turned by a symmetry
    if (const double d = mean_distance(points, X_WB, X_WS); d < best) {
      best = d;
      nearest = X_WS;
    }
  }
  return nearest;
}

double goal_flow(const ObjectPoints& points, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_WG) {
  if (points.local.empty()) return 0;
  return mean_distance(points, X_WB, nearest_goal(points, X_WB, X_WG));
}

Eigen::Isometry3d goal_at(const Eigen::Isometry3d& X_WG, const Eigen::Isometry3d& X_WB) {
  Eigen::Isometry3d X_WG_here = X_WG;
  X_WG_here.translation().head<2>() = X_WB.translation().head<2>();
  return X_WG_here;
}

}  // namespace exg::reposing

namespace exg::reposing {

Eigen::Isometry3d align_axes(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& size,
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
  Eigen::Isometry3d X_WB_aligned = X_WB;
  for (int i = 0; i < 3; ++i) X_WB_aligned.linear().col(i) = X_WB.linear().col(best[i]);
  if (X_WB_aligned.linear().determinant() < 0) X_WB_aligned.linear().col(2) *= -1;
  if (aligned_size) *aligned_size = Eigen::Vector3d(size[best[0]], size[best[1]], size[best[2]]);
  return X_WB_aligned;
}

}  // namespace exg::reposing
