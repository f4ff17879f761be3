#include "components/grasping/antipodal.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace exg::grasping {

namespace {

// Points grouped by normal: each group holds the points within kGroupAngle of its
// first member's normal. The second contact's normal must lie in the friction cone
// around the first's reversed normal, so only groups whose direction comes within
// cone + kGroupAngle of it can hold one: on a box, a sixth of the points are looked at.
// A cloud with too many directions (a noisy or round object) is one group: a full scan.
class NormalGroups {
 public:
  explicit NormalGroups(const std::vector<Eigen::Vector3d>& unit_normals) : n_(unit_normals.size()) {
    const double cos_group = std::cos(kGroupAngle);
    for (std::size_t j = 0; j < unit_normals.size(); ++j) {
      const Eigen::Vector3d& nj = unit_normals[j];
      if (!nj.allFinite()) continue;
      std::size_t g = 0;
      while (g < dirs_.size() && dirs_[g].dot(nj) < cos_group) ++g;
      if (g == dirs_.size()) {
        if (dirs_.size() == kMaxGroups) {
          all_ = true;
          return;
        }
        dirs_.push_back(nj);
        members_.emplace_back();
      }
      members_[g].push_back(j);
    }
  }
  // Calls f(j) for every point whose normal may be within `cone` of `dir`.
  template <class F>
  void visit(const Eigen::Vector3d& dir, double cone, F&& f) const {
    if (all_) {
      for (std::size_t j = 0; j < n_; ++j) f(j);
      return;
    }
    const double cos_reach = std::cos(std::min(M_PI, cone + kGroupAngle));
    for (std::size_t g = 0; g < dirs_.size(); ++g)
      if (dirs_[g].dot(dir) >= cos_reach)
        for (std::size_t j : members_[g]) f(j);
  }

 private:
  static constexpr double kGroupAngle = 5 * M_PI / 180;
  static constexpr std::size_t kMaxGroups = 64;
  std::size_t n_;
  std::vector<Eigen::Vector3d> dirs_;
  std::vector<std::vector<std::size_t>> members_;
  bool all_ = false;
};

}  // namespace

HandModel::HandModel(planners::RobotModel& robot) : robot_(robot) {}

GraspModels::GraspModels(const planners::GripperFacts& gripper, const std::string& scene_xml)
    : robot(planners::kRobotFile, gripper), world(scene_xml), hand(robot) {}

std::vector<planners::PlacedShape> HandModel::relative_to_tcp(double width, const std::function<bool(int)>& keep) const {
  // Each shape's pose in the TCP's frame (T), from the robot at home (base frame R).
  robot_.set(planners::RobotModel::kHome, width);
  const Eigen::Isometry3d X_TR = robot_.tcp().inverse();
  std::vector<planners::PlacedShape> relative;
  for (const auto& g : robot_.collision_geoms()) {
    if (!keep(g.body)) continue;
    planners::PlacedShape s;
    s.name = g.name;
    s.type = g.type;
    s.fingertip = g.fingertip;
    std::copy(g.size, g.size + 3, s.size);
    s.pose = X_TR * robot_.geom_pose(g.geom);  // X_TS
    relative.push_back(s);
  }
  return relative;
}

std::vector<planners::PlacedShape> HandModel::at(const Eigen::Isometry3d& X_WT, double width) const {
  auto cached = relative_.find(width);
  if (cached == relative_.end()) {
    if (relative_.size() >= kCachedWidths) relative_.clear();
    const mjModel* m = robot_.model();
    const int hand = mj_name2id(m, mjOBJ_BODY, "hand");
    // The hand and the fingers: bodies in the hand's subtree.
    auto in_hand = [&](int b) {
      while (b > 0 && b != hand) b = m->body_parentid[b];
      return b == hand;
    };
    cached = relative_.emplace(width, relative_to_tcp(width, in_hand)).first;
  }
  std::vector<planners::PlacedShape> out = cached->second;
  for (auto& s : out) s.pose = X_WT * s.pose;  // X_WS = X_WT X_TS
  return out;
}

std::vector<planners::PlacedShape> HandModel::wrist_at(const Eigen::Isometry3d& X_WT) const {
  const int wrist = robot_.model()->body_parentid[mj_name2id(robot_.model(), mjOBJ_BODY, "hand")];
  std::vector<planners::PlacedShape> out = relative_to_tcp(0.0, [&](int b) { return b == wrist; });
  for (auto& s : out) s.pose = X_WT * s.pose;
  return out;
}

AntipodalContacts antipodal_contacts(const std::vector<float>& xyz, const std::vector<float>& normals,
                                     const AntipodalParams& p) {
  if (xyz.size() != normals.size() || xyz.size() % 3 != 0)
    throw std::invalid_argument("points and normals must have the same number of x y z triples");
  const std::size_t n = xyz.size() / 3;
  AntipodalContacts out;
  if (n < 2) return out;
  auto P = [&](std::size_t i) { return Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]); };
  std::vector<Eigen::Vector3d> unit_normals(n);
  for (std::size_t j = 0; j < n; ++j)
    unit_normals[j] = Eigen::Vector3d(normals[3 * j], normals[3 * j + 1], normals[3 * j + 2]).normalized();
  const NormalGroups groups(unit_normals);
  const double cone = std::atan(p.friction), cos_cone = std::cos(cone);
  const double ray_radius_sq = p.ray_radius_m * p.ray_radius_m;
  for (std::size_t i = 0; i < n; ++i) out.centroid += P(i);
  out.centroid /= static_cast<double>(n);

  std::mt19937_64 rng(p.seed);
  for (int k = 0; k < p.samples; ++k) {
    const std::size_t i = rng() % n;
    const Eigen::Vector3d pi = P(i), ni = unit_normals[i];
    if (!ni.allFinite()) continue;
    // The second contact: on the line into the object along -n, facing back, the one
    // facing back most squarely (the first in the cloud among equals).
    std::size_t best = n;
    double best_cos = cos_cone;
    groups.visit(-ni, cone, [&](std::size_t j) {
      const double c = unit_normals[j].dot(-ni);
      if (!(c > best_cos || (c == best_cos && best != n && j < best))) return;
      const Eigen::Vector3d d = P(j) - pi;
      const double t = d.dot(-ni);
      if (t < 0.005 || t > p.gripper.stroke_m) return;
      if ((d + t * ni).squaredNorm() > ray_radius_sq) return;
      best = j, best_cos = c;
    });
    if (best == n) continue;
    const Eigen::Vector3d pj = P(best);
    const Eigen::Vector3d axis = (pj - pi).normalized();  // closing line, from i to j
    const double c1 = ni.dot(-axis), c2 = unit_normals[best].dot(axis);
    if (c1 < cos_cone || c2 < cos_cone) continue;  // friction cones at both contacts
    if ((pj - pi).norm() > p.gripper.stroke_m - 0.004) continue;
    out.pairs.push_back({pi, pj, axis.unitOrthogonal(), std::min(c1, c2)});
  }
  return out;
}

std::vector<Grasp6D> grasps_at(const AntipodalContacts& contacts, const Eigen::Isometry3d& object_pose,
                               const HandModel& hand, const planners::CollisionWorld& world,
                               const AntipodalParams& p) {
  const Eigen::Vector3d down(0, 0, -1);
  const Eigen::Vector3d centroid = object_pose * contacts.centroid;
  // Every grasp first, scored; the hand's collision check (the expensive part) then
  // runs best first, and stops once max_grasps are found.
  std::vector<Grasp6D> scored;
  scored.reserve(contacts.pairs.size() * static_cast<std::size_t>(std::max(0, p.approaches)));
  for (const ContactPair& c : contacts.pairs) {
    const Eigen::Vector3d pi = object_pose * c.first, pj = object_pose * c.second;
    const Eigen::Vector3d axis = (pj - pi).normalized();
    const Eigen::Vector3d mid = (pi + pj) / 2;
    const double width = (pj - pi).norm();
    // Gravity's lever about the closing line once lifted: the centroid's offset across it.
    const double off_centre = std::abs((centroid - mid).dot(Eigen::Vector3d::UnitZ().cross(axis)));
    // Approach directions around the closing axis; prefer from above.
    const Eigen::Vector3d u = object_pose.linear() * c.ortho, v = axis.cross(u);
    for (int a = 0; a < p.approaches; ++a) {
      const double th = 2 * M_PI * a / p.approaches;
      const Eigen::Vector3d z = (std::cos(th) * u + std::sin(th) * v).normalized();
      const double up = z.dot(down);
      if (up < p.min_up_approach) continue;
      Grasp6D g;
      g.tcp.linear().col(1) = axis;
      g.tcp.linear().col(2) = z;
      g.tcp.linear().col(0) = axis.cross(z);
      g.tcp.translation() = mid + p.gripper.pad_centre_above_tcp_m * z;
      g.width = width;
      g.antipodality = c.antipodality;
      g.approach = up;
      g.off_centre = off_centre;
      g.score = g.antipodality + 0.5 * up - p.off_centre_per_m * off_centre;
      scored.push_back(g);
    }
  }
  std::stable_sort(scored.begin(), scored.end(), [](const Grasp6D& x, const Grasp6D& y) { return x.score > y.score; });
  std::vector<Grasp6D> out;
  for (const Grasp6D& g : scored) {
    if (p.max_grasps > 0 && static_cast<int>(out.size()) >= p.max_grasps) break;
    if (!world.check_shapes(hand.at(g.tcp, std::min(p.gripper.stroke_m, g.width + 0.02)), true).collides) out.push_back(g);
  }
  return out;
}

std::vector<Grasp6D> sample_antipodal_grasps(const std::vector<float>& xyz, const std::vector<float>& normals,
                                             const HandModel& hand, const planners::CollisionWorld& world,
                                             const AntipodalParams& p) {
  return grasps_at(antipodal_contacts(xyz, normals, p), Eigen::Isometry3d::Identity(), hand, world, p);
}

}  // namespace exg::grasping
