// The simulated world: models/scene.xml in MuJoCo, one episode at a time, and the
// low-level control that runs at every physics step (joint PD with bias
// compensation, Cartesian impedance for pushes, force-limited fingers).
// No DDS in here; the sim component adapts it.
#pragma once
#include <array>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "components/sim/episode.hpp"
#include "planners/gripper_facts.hpp"

namespace exg::sim {

constexpr int kArmDof = 7;
using JointVector = std::array<double, kArmDof>;

// The Panda's "ready" pose: hand above the near half of the bin, pointing down.
constexpr JointVector kHomeJoints{0.0, -0.7854, 0.0, -2.3562, 0.0, 1.5708, 0.7854};


struct RobotStateData {
  double time = 0;
  JointVector q{}, qd{};
  double ee_position[3]{};     // tool centre point (site "tcp"), world frame
  double ee_quaternion[4]{};   // w, x, y, z
  double finger_width = 0;     // m, distance between the pads
  double gripper_force = 0;    // N, the fingers' mean motor force (at the grip force: stalled)
  double wrist_force[3]{};     // N, world frame: net force of everything else on the robot's contacts
};

struct BoxTruth {
  double position[3];
  double quaternion[4];  // w, x, y, z
  double size[3];
  double mass;
};

class World {
 public:
  // Loads the scene with `gripper`'s stroke, grip force and pad friction.
  // @throws std::runtime_error with MuJoCo's message; std::invalid_argument for bad facts.
  explicit World(const std::string& scene_xml, const planners::GripperFacts& gripper = planners::default_gripper());
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Starts `episode`: box size, mass, friction and pose set, arm at home, gripper
  // open, then `settle_s` of physics so the box comes to rest.
  void reset(const EpisodeSpec& episode, double settle_s = 0.3);

  // One physics step under the current control mode.
  void step();
  double time() const { return d_->time; }
  double timestep() const { return m_->opt.timestep; }

  // Control references, applied at every step until changed.
  void hold_joints(const JointVector& q, const JointVector& qd = {});
  // Cartesian impedance on the TCP towards this position (orientation held).
  void hold_tcp(const double position[3], const double quaternion[4]);
  void set_gripper(double width_m, double force_N);

  // Puts the arm, the fingers and the box (position; quaternion w, x, y, z) where an
  // episode had them, without physics: for pictures of a recorded moment.
  void show(const JointVector& q, double finger_width, const double box_position[3], const double box_quaternion[4]);

  RobotStateData robot_state() const;
  BoxTruth box_truth() const;  // for the evaluator and tests only
  // Sum of normal forces of contacts between the robot and anything else.
  double robot_contact_force() const;
  bool box_between_fingers() const;  // both pads touch the box: for the evaluator only
  double floor_z() const;            // top of the bin floor (geom "bin_floor")
  double finger_speed() const;       // the faster finger's |velocity|, m/s

  const mjModel* model() const { return m_; }
  const mjData* data() const { return d_; }
  const EpisodeSpec& episode() const { return episode_; }
  const planners::GripperFacts& gripper() const { return gripper_; }
  JointVector lower_limits() const;
  JointVector upper_limits() const;
  static constexpr std::array<double, kArmDof> kTorqueLimits{87, 87, 87, 87, 12, 12, 12};

 private:
  void apply_control();
  bool is_robot_geom(int geom) const;

  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  planners::GripperFacts gripper_;
  EpisodeSpec episode_;
  std::array<int, kArmDof> qpos_adr_{}, dof_adr_{};
  int finger_qpos_[2]{}, finger_dof_[2]{};
  int tcp_site_ = -1, box_body_ = -1, box_geom_ = -1, box_qpos_ = -1, box_dof_ = -1;
  int pad_geom_[2]{};
  int floor_geom_ = -1;
  int first_robot_body_ = -1, last_robot_body_ = -1;

  enum class Mode { joints, tcp } mode_ = Mode::joints;
  JointVector q_ref_{}, qd_ref_{};
  double x_ref_[3]{}, quat_ref_[4]{1, 0, 0, 0};
  double finger_ref_ = 0, finger_force_ = 0;  // set from the gripper's facts at load
};

}  // namespace exg::sim
