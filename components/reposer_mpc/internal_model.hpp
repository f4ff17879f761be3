// The reposer's own physics: a MuJoCo model of the static scene (table and bin,
// read from models/scene.xml), the box as perception fitted it with nominal mass
// and friction, and the closed hand as a free-floating pusher that follows a push
// on stiff servos, so friction at the pads acts as it does on the real arm. It
// never sees the simulator's true box. No DDS.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "components/reposing/reposer.hpp"
#include "planners/collision_world.hpp"
#include "planners/gripper_facts.hpp"
#include "planners/scene_statics.hpp"

namespace exg::reposer_mpc {

// The physics the model assumes; the true ones vary per episode.
struct NominalPhysics {
  double density = 110;            // kg/m^3, the middle of the sim's range
  double friction = 0.55;          // table and bin sliding friction
  double pad_friction = planners::default_gripper().pad_friction;  // the finger pads
  // N/m of the servos that move the hand: the arm presses about this hard past a contact
  // (`exg_bench_reposer stiffness`: 48 N at 4 cm into a box held by a wall).
  double pusher_stiffness = 1200;
  // N the servos push with at most along the world's x and y (0: no limit). The arm's
  // wrist does not push harder sideways: joint 6's 12 N m at a lever of about 0.2 m to
  // the pads stalls it at 40-60 N (exg_push_replay on ten large_boxes seeds: 26 of the 32
  // pushes the arm stalled on had joint 6 at its limit); an unlimited model hand stands
  // boxes up that the arm only presses on.
  double pusher_max_force_N = 0;
};

// One push in the HACMan action space, world frame: what every reposer proposes.
using PushAction = reposing::Push;

struct RolloutOptions {
  double speed_mps = 0.05;    // along the push, as executed
  double standoff_m = 0.01;   // the hand starts this far off the contact (the real approach is longer but free)
  double retreat_m = 0.05;    // straight up after the push, as executed
  double settle_s = 0.5;      // physics after the hand has gone, before the pose is read
  // The arm gives up a push it cannot finish: its pushes are joint trajectories (the
  // sim's 40 N `max_push_force_N` stops only Cartesian moves, the executive's lifts),
  // and it stalls where a wrist joint reaches its torque limit, short of the goal
  // (exg_push_replay). With these set the model's hand gives up at a force or a lag
  // instead, so that a push the arm would not finish is predicted as aborted. 0: never, the default: on seeds 0-22 a reposer that avoided
  // the pushes its model gave up on grasped 15 boxes where one that pressed on grasped
  // 20 (README, "Re-posing under physics it does not know").
  double give_up_force_N = 0;
  double give_up_lag_m = 0;
  // Called every `observe_every` steps with the sim time, the box's pose and the TCP's
  // position, e.g. to trace a rollout; may be empty.
  std::function<void(double, const Eigen::Isometry3d&, const Eigen::Vector3d&)> observer;
  int observe_every = 50;
};

using planners::StaticGeom;  // planners::load_scene_statics gives the scene's

// The friction cones the model steps, by their MJCF names ("elliptic", "pyramidal").
// @throws std::invalid_argument for another cone or name.
const char* cone_name(mjtCone cone);
mjtCone cone_named(const std::string& name);

class InternalModel {
 public:
  // Room for contacts in one step: four times the most (27) seen in any rollout of the
  // decision bench's seeds; the hand pressing a 0.30 m box into a corner uses under half.
  static constexpr int kMaxContacts = 64;
  // mjtNums of MuJoCo's stack in each data. Its default (5 (njmax + nv)^2, 2.8 MB with
  // elliptic cones) is room for the dense matrices of the dual solvers, and a decision
  // makes six data; the Newton solver used under a thousand for the box pressed into a
  // corner (InternalModel.HasRoomForEveryContactOfALargeBoxPressedIntoACorner).
  static constexpr int kStack = 32768;

  // `hand` is the closed hand's shapes with the TCP at the origin (grasping's HandModel).
  // `cone` is MuJoCo's friction cone: elliptic as the sim's (models/scene.xml), or
  // pyramidal, which its Newton solver prices in far fewer operations (no rank-one
  // updates of the Hessian per cone per iteration) at a slightly softer friction (a
  // 1 kg box pushed with 3 N, under its friction limit, creeps 0.17 mm in a second
  // against an elliptic cone's 0.11 mm, impratio 10 in both).
  // @throws std::invalid_argument for a cone cone_name() does not know; std::runtime_error
  // when MuJoCo rejects the model (e.g. a non-positive size).
  InternalModel(const std::vector<StaticGeom>& statics, const std::vector<planners::PlacedShape>& hand,
                const Eigen::Vector3d& box_size, const NominalPhysics& physics, double timestep_s = 0.002,
                mjtCone cone = mjCONE_ELLIPTIC);
  // `like`'s model with `physics`' friction and density in place of its own, the same
  // model as compiling them would give (InternalModel.ALikeModelIsTheOneItsPhysicsCompileTo)
  // without MuJoCo's loader, which compiles one model at a time: an ensemble's other
  // models cost a copy each instead of a compile.
  InternalModel(const InternalModel& like, const NominalPhysics& physics);
  ~InternalModel();
  const mjModel* mj() const { return m_; }
  InternalModel(const InternalModel&) = delete;
  InternalModel& operator=(const InternalModel&) = delete;

  // One per thread: rollouts only write their own data.
  class Data {
   public:
    explicit Data(const InternalModel& model);
    ~Data();
    Data(const Data&) = delete;
    Data& operator=(const Data&) = delete;

    // Puts the box at `pose`, the hand out of the way, and runs `settle_s` of physics.
    void start(const Eigen::Isometry3d& pose, double settle_s);
    // Runs `action` from the last start (or the state `restore` saved). True when the
    // hand gave up on the way (RolloutOptions::give_up_*): the arm would report "blocked".
    bool push(const PushAction& action, const RolloutOptions& options);
    Eigen::Isometry3d box_pose() const;
    // The normal forces of every contact the hand is in, as the sim's robot_contact_force.
    double hand_contact_force() const;
    // The most contacts any step since this data was made had (kMaxContacts at most),
    // and the most of its stack a step used (kStack at most: more stops the process).
    int most_contacts() const;
    int most_stack() const;
    // Saves / restores the whole physical state, so many rollouts share one start.
    void save();
    void restore();
    // Starts where `other` (of the same model) saved, as if this data had got there.
    void start_as(const Data& other);

   private:
    // The servos' target for the TCP (and the hand's turn about z).
    void hold_hand(const Eigen::Vector3d& tcp, double yaw);
    // Puts the hand at `tcp`, at rest, and holds it there.
    void place_hand(const Eigen::Vector3d& tcp, double yaw);
    // Moves the target in a straight line to `tcp` at the push speed, stepping physics.
    // With `guarded`, stops early and returns false where the arm would give up.
    bool run_to(const Eigen::Vector3d& tcp, double yaw, const RolloutOptions& o, bool guarded = false);
    void step(const RolloutOptions& o);
    const InternalModel& model_;
    std::vector<int> sizes_;  // its model's counts: where it goes when freed (internal_model.cpp's pool)
    mjData* d_;
    Eigen::Vector3d target_ = Eigen::Vector3d::Zero();  // where the servos hold the TCP
    std::vector<mjtNum> saved_;
    long steps_ = 0;
  };

 private:
  friend class Data;
  // `like`, once `physics` is found to differ from its own in friction and density
  // only (before its model is copied, so a refusal leaks nothing).
  static const InternalModel& check_like(const InternalModel& like, const NominalPhysics& physics);
  mjModel* m_ = nullptr;
  int box_body_ = -1, hand_body_ = -1, hand_qpos_ = -1, hand_dof_ = -1;
  Eigen::Vector3d box_size_ = Eigen::Vector3d::Zero();
  NominalPhysics physics_;
};

}  // namespace exg::reposer_mpc
