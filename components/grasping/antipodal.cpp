#include "components/grasping/antipodal.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace exg::grasping {

HandModel::HandModel(planners::RobotModel& robot) : robot_(robot) {}

GraspModels::GraspModels()
    : robot(EXG_SOURCE_DIR "/models/panda.xml"), world(EXG_SOURCE_DIR "/models/scene.xml"), hand(robot) {}

std::vector<planners::PlacedShape> HandModel::at(const Eigen::Isometry3d& tcp, double width) const {
  if (width != cached_width_) {
    robot_.set(planners::RobotModel::kHome, width);
    const Eigen::Isometry3d tcp_inv = robot_.tcp().inverse();
    const int hand = mj_name2id(robot_.model(), mjOBJ_BODY, "hand");
    relative_.clear();
    for (const auto& g : robot_.collision_geoms()) {
      // The hand and the fingers: bodies in the hand's subtree.
      int b = g.body;
      while (b > 0 && b != hand) b = robot_.model()->body_parentid[b];
      if (b != hand) continue;
      planners::PlacedShape s;
      s.name = g.name;
      s.type = g.type;
      s.fingertip = g.fingertip;
      std::copy(g.size, g.size + 3, s.size);
      s.pose = tcp_inv * robot_.geom_pose(g.geom);
      relative_.push_back(s);
    }
    cached_width_ = width;
  }
  std::vector<planners::PlacedShape> out = relative_;
  for (auto& s : out) s.pose = tcp * s.pose;
  return out;
}

std::vector<Grasp6D> sample_antipodal_grasps(const std::vector<float>& xyz, const std::vector<float>& normals,
                                             const HandModel& hand, const planners::CollisionWorld& world,
                                             const AntipodalParams& p) {
  if (xyz.size() != normals.size() || xyz.size() % 3 != 0)
    throw std::invalid_argument("points and normals must have the same number of x y z triples");
  const std::size_t n = xyz.size() / 3;
  std::vector<Grasp6D> out;
  if (n < 2) return out;
  auto P = [&](std::size_t i) { return Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]); };
  auto N = [&](std::size_t i) { return Eigen::Vector3d(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]); };
  const double cos_cone = std::cos(std::atan(p.friction));
  std::mt19937_64 rng(p.seed);
  const Eigen::Vector3d down(0, 0, -1);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) centroid += P(i);
  centroid /= static_cast<double>(n);

  for (int k = 0; k < p.samples; ++k) {
    const std::size_t i = rng() % n;
    const Eigen::Vector3d pi = P(i), ni = N(i).normalized();
    if (!ni.allFinite()) continue;
    // The second contact: on the line into the object along -n, facing back.
    std::size_t best = n;
    double best_cos = cos_cone;
    for (std::size_t j = 0; j < n; ++j) {
      const Eigen::Vector3d d = P(j) - pi;
      const double t = d.dot(-ni);
      if (t < 0.005 || t > p.stroke_m) continue;
      if ((d + t * ni).norm() > p.ray_radius_m) continue;
      const double c = N(j).normalized().dot(-ni);
      if (c > best_cos) best = j, best_cos = c;
    }
    if (best == n) continue;
    const Eigen::Vector3d pj = P(best);
    const Eigen::Vector3d axis = (pj - pi).normalized();  // closing line, from i to j
    const double c1 = ni.dot(-axis), c2 = N(best).normalized().dot(axis);
    if (c1 < cos_cone || c2 < cos_cone) continue;  // friction cones at both contacts
    const double width = (pj - pi).norm();
    if (width > p.stroke_m - 0.004) continue;
    const Eigen::Vector3d mid = (pi + pj) / 2;
    // Gravity's lever about the closing line once lifted: the centroid's offset across it.
    const double off_centre = std::abs((centroid - mid).dot(Eigen::Vector3d::UnitZ().cross(axis)));
    // Approach directions around the closing axis; prefer from above.
    const Eigen::Vector3d u = axis.unitOrthogonal(), v = axis.cross(u);
    for (int a = 0; a < p.approaches; ++a) {
      const double th = 2 * M_PI * a / p.approaches;
      const Eigen::Vector3d z = (std::cos(th) * u + std::sin(th) * v).normalized();
      const double up = z.dot(down);
      if (up < p.min_up_approach) continue;
      Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
      tcp.linear().col(1) = axis;
      tcp.linear().col(2) = z;
      tcp.linear().col(0) = axis.cross(z);
      tcp.translation() = mid + p.pad_centre_above_tcp_m * z;
      const double opening = std::min(p.stroke_m, width + 0.02);
      if (world.check_shapes(hand.at(tcp, opening), true).collides) continue;
      Grasp6D g;
      g.tcp = tcp;
      g.width = width;
      g.antipodality = std::min(c1, c2);
      g.approach = up;
      g.off_centre = off_centre;
      g.score = g.antipodality + 0.5 * up - p.off_centre_per_m * off_centre;
      out.push_back(g);
    }
  }
  std::sort(out.begin(), out.end(), [](const Grasp6D& x, const Grasp6D& y) { return x.score > y.score; });
  return out;
}

}  // namespace exg::grasping
