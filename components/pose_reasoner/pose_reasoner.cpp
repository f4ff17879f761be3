#include "components/pose_reasoner/pose_reasoner.hpp"

#include <algorithm>
#include <cmath>

#include "components/perception/perception.hpp"

namespace exg::pose_reasoner {

namespace {

double rotation_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

// Whether a box of the same size at poses a and b occupies the same space: the same
// centre and a rotation between them that is one of the box's symmetries (within half
// a degree). Resting on a face or on the opposite one, at some yaws, is such a pair.
bool same_placement(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  if ((a.translation() - b.translation()).norm() > 1e-6) return false;
  const Eigen::Matrix3d d = a.linear().transpose() * b.linear();
  const double cos_tol = std::cos(0.5 * M_PI / 180);
  for (int i = 0; i < 3; ++i)
    if (std::abs(d(i, i)) < cos_tol) return false;
  return true;
}

const char* face_name(int axis, int sign) {
  static const char* names[3][2] = {{"-x", "+x"}, {"-y", "+y"}, {"-z", "+z"}};
  return names[axis][sign > 0];
}

}  // namespace

grasping::AntipodalContacts box_contacts(const Eigen::Vector3d& size, const grasping::AntipodalParams& sampler) {
  std::vector<float> normals;
  const auto xyz = perception::sample_box_surface(Eigen::Isometry3d::Identity(), size, 0.006, &normals);
  return grasping::antipodal_contacts(xyz, normals, sampler);
}

GoalDecision reason_goal(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& size, planners::RobotModel& robot,
                         planners::CollisionWorld& world, const grasping::HandModel& hand, const ReasonerParams& p) {
  GoalDecision out;
  const Eigen::Matrix3d R_WB = X_WB.linear();
  grasping::AntipodalParams sampler = p.sampler;
  sampler.max_grasps = p.grasps_checked;  // only those are tried for reachability
  const auto contacts = box_contacts(size, sampler);
  std::vector<std::size_t> evaluated;  // candidates whose grasps were looked for
  for (int axis = 0; axis < 3; ++axis) {
    for (const int sign : {-1, 1}) {
      // Rotate the box so its face (axis, sign) points down, the least rotation that does.
      const Eigen::Vector3d n = R_WB.col(axis) * sign;
      const Eigen::Quaterniond tilt = Eigen::Quaterniond::FromTwoVectors(n, Eigen::Vector3d(0, 0, -1));
      const double height = size[axis];
      for (int k = 0; k < p.yaw_samples; ++k) {
        const double yaw = M_PI * k / p.yaw_samples;
        CandidatePose c;
        c.face = face_name(axis, sign);
        const Eigen::Matrix3d R_WC = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * tilt.toRotationMatrix() * R_WB;
        // Footprint at this orientation; keep the box where it is, moved inside the bin if needed.
        Eigen::Vector3d ext = Eigen::Vector3d::Zero();
        for (int j = 0; j < 3; ++j) ext += (R_WC.col(j) * size[j] / 2).cwiseAbs();
        Eigen::Vector3d centre = X_WB.translation();
        const double room_x = p.bin.half_x - ext.x(), room_y = p.bin.half_y - ext.y();
        c.pose.linear() = R_WC;
        c.rotation_rad = rotation_between(R_WC, R_WB);
        if (room_x < 0 || room_y < 0) {
          c.rejected = "does not fit in the bin at this yaw";
          out.candidates.push_back(c);
          continue;
        }
        centre.x() = std::clamp(centre.x(), p.bin.center_x - room_x, p.bin.center_x + room_x);
        centre.y() = std::clamp(centre.y(), p.bin.center_y - room_y, p.bin.center_y + room_y);
        centre.z() = p.bin.floor_z + height / 2;
        c.pose.translation() = centre;
        c.wall_distance_m = std::min({room_x - std::abs(centre.x() - p.bin.center_x),
                                      room_y - std::abs(centre.y() - p.bin.center_y)});
        // The same placement as one already weighed (the opposite face down): its verdict.
        const auto twin = std::find_if(evaluated.begin(), evaluated.end(), [&](std::size_t weighed) {
          return same_placement(out.candidates[weighed].pose, c.pose);
        });
        if (twin != evaluated.end()) {
          const CandidatePose& t = out.candidates[*twin];
          c.grasps = t.grasps, c.top_grasps = t.top_grasps, c.score = t.score, c.rejected = t.rejected;
          out.candidates.push_back(c);
          continue;
        }
        evaluated.push_back(out.candidates.size());
        // Grasps on the box in this pose.
        world.set_object({c.pose, size});
        const auto grasps = grasping::grasps_at(contacts, c.pose, hand, world, sampler);
        if (grasps.empty()) {
          c.rejected = "no antipodal grasp fits the stroke without the hand hitting the table, bin or box";
          out.candidates.push_back(c);
          continue;
        }
        int reachable = 0, colliding = 0;
        for (std::size_t g = 0; g < grasps.size() && static_cast<int>(g) < p.grasps_checked; ++g) {
          const auto q = robot.inverse(grasps[g].tcp, planners::RobotModel::kHome);
          if (!q) continue;
          robot.set(*q, std::min(p.sampler.gripper.stroke_m, grasps[g].width + 0.02));
          if (world.check(robot, planners::Allowed::fingertips_on_object).collides) {
            ++colliding;
            continue;
          }
          ++reachable;
          c.top_grasps.push_back(grasps[g]);
        }
        c.grasps = reachable;
        if (reachable == 0) {
          c.rejected = colliding > 0 ? "every grasp the arm reaches makes the arm collide"
                                     : "no grasp is reachable (no inverse kinematics)";
          out.candidates.push_back(c);
          continue;
        }
        c.score = reachable * c.top_grasps.front().score;
        out.candidates.push_back(c);
      }
    }
  }
  // The best score; among near-ties the least rotation, then a wall close enough to pivot on.
  const CandidatePose* best = nullptr;
  auto better = [&](const CandidatePose& a, const CandidatePose& b) {
    if (a.score > b.score * (1 + p.tie_margin)) return true;
    if (b.score > a.score * (1 + p.tie_margin)) return false;
    if (std::abs(a.rotation_rad - b.rotation_rad) > 0.05) return a.rotation_rad < b.rotation_rad;
    const bool wa = a.wall_distance_m < p.wall_pivot_m, wb = b.wall_distance_m < p.wall_pivot_m;
    if (wa != wb) return wa;
    return a.score > b.score;
  };
  for (const auto& c : out.candidates)
    if (c.rejected.empty() && (!best || better(c, *best))) best = &c;
  if (best) {
    out.found = true;
    out.goal = *best;
    for (auto& c : out.candidates)
      if (c.rejected.empty() && &c != best) c.rejected = "a better pose exists (score " + std::to_string(c.score) + ")";
  }
  world.clear_object();
  return out;
}

}  // namespace exg::pose_reasoner
