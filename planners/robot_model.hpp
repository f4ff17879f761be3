// The Panda as the planners see it, read from models/panda.xml through MuJoCo —
// the same file the sim loads (one source of truth): forward kinematics of every
// link, the TCP Jacobian, inverse kinematics, and each link's collision geoms.
// No DDS. Not thread-safe: one RobotModel per thread.
#pragma once
#include <array>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "planners/gripper_facts.hpp"

namespace exg::planners {

constexpr int kDof = 7;
using Joints = std::array<double, kDof>;

// Panda limits from Franka's datasheet.
constexpr Joints kMaxVelocity{2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};     // rad/s
constexpr Joints kMaxAcceleration{15, 7.5, 10, 12.5, 15, 20, 20};               // rad/s^2

struct CollisionGeom {
  int geom = -1;       // MuJoCo geom id
  int body = -1;
  std::string name;
  int type = 0;        // mjtGeom
  double size[3]{};    // MuJoCo's geom size
  bool fingertip = false;  // a finger pad: the only part allowed to touch the object
};

struct IkOptions {
  double position_tolerance_m = 0.001;
  double rotation_tolerance_rad = 0.01;
  int max_iterations = 200;
  int restarts = 20;       // random seeds tried after the given one
  uint64_t seed = 1;       // for the random restarts: the same query gives the same answer
};

class RobotModel {
 public:
  // @throws std::runtime_error with MuJoCo's message, or when the MJCF lacks the
  //         Panda's joints, fingers or TCP site.
  explicit RobotModel(const std::string& robot_xml, const GripperFacts& gripper = default_gripper());
  ~RobotModel();
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;

  const Joints& lower() const { return lower_; }
  const Joints& upper() const { return upper_; }
  bool within_limits(const Joints& q) const;

  // Sets the configuration (finger opening in m, both fingers together) and computes
  // every body's and geom's pose. Queries below refer to the last call.
  void set(const Joints& q, double finger_width_m);
  void set(const Joints& q) { set(q, gripper_.stroke_m); }  // fingers fully open
  const GripperFacts& gripper() const { return gripper_; }
  Eigen::Isometry3d tcp() const;  // tool centre point, in the robot base frame
  Eigen::Isometry3d geom_pose(int geom) const;
  // Every body's pose (link0 ... the fingers), by name, the world body left out.
  std::vector<std::pair<std::string, Eigen::Isometry3d>> body_poses() const;
  // 6 x 7 Jacobian of the TCP: linear rows first, then angular, in the base frame.
  Eigen::Matrix<double, 6, kDof> tcp_jacobian();

  const std::vector<CollisionGeom>& collision_geoms() const { return geoms_; }
  const mjModel* model() const { return m_; }

  Eigen::Isometry3d forward(const Joints& q) {
    set(q);
    return tcp();
  }

  // Joint angles whose TCP is at `target`, from `seed` first, then random restarts.
  // nullopt when none converges within the tolerances and the limits.
  std::optional<Joints> inverse(const Eigen::Isometry3d& target, const Joints& seed, const IkOptions& options = {});

  static constexpr Joints kHome{0.0, -0.7854, 0.0, -2.3562, 0.0, 1.5708, 0.7854};

 private:
  bool solve_from(const Eigen::Isometry3d& target, Joints& q, const IkOptions& o);

  GripperFacts gripper_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::array<int, kDof> qpos_{}, dof_{};
  int finger_qpos_[2]{};
  int tcp_site_ = -1;
  Joints lower_{}, upper_{};
  std::vector<CollisionGeom> geoms_;
};

}  // namespace exg::planners
