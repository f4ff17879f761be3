// The motions the reposers and the grasp stage ask for, as timed joint
// trajectories: push (free-space approach, straight move to contact, straight
// push) and grasp (pre-grasp, straight approach, close, straight lift). Each
// returns the trajectory segments or a typed failure. No DDS.
#pragma once
#include <string>
#include <vector>

#include "planners/joint_planner.hpp"

namespace exg::planners {

struct Segment {
  enum class Kind { trajectory, gripper };
  Kind kind = Kind::trajectory;
  std::string label;               // "approach", "to_contact", "push", "close", "lift", ...
  std::vector<TimedPoint> points;  // for trajectories
  double gripper_width_m = 0;      // for gripper segments
  // Joint tolerance at the end; looser where the hand presses on the object and the
  // arm's compliance leaves it short of the planned path (0: the executor's default).
  double goal_tolerance_rad = 0;
};

struct Plan {
  PlanStatus status = PlanStatus::INVALID_REQUEST;
  std::string message;
  std::vector<Segment> segments;
  double planning_time_s = 0;
  bool ok() const { return status == PlanStatus::SUCCESS; }
};

struct PushRequest {
  Eigen::Vector3d contact = Eigen::Vector3d::Zero();  // point on the object, world frame
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();   // object surface normal there, pointing out
  Eigen::Vector3d motion = Eigen::Vector3d::Zero();   // how far and where to push, m
  double standoff_m = 0.05;   // pre-contact distance along the normal
  double speed_mps = 0.05;    // along the straight segments
  double retreat_m = 0.05;    // straight up after the push, so the next motion starts free
};

struct GraspRequest {
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();  // TCP pose at the grasp; its z axis approaches
  double opening_m = 0;       // finger opening before closing, in (0, the stroke]
  double approach_m = 0.10;   // pre-grasp distance back along the approach axis
  double lift_m = 0.15;       // straight up after closing
  double speed_mps = 0.05;
};

struct StraightOptions {
  double step_m = 0.005;         // Cartesian spacing of the IK samples
  double max_joint_jump_rad = 0.15;
};

Plan plan_push(RobotModel& robot, const CollisionWorld& world, const Joints& start, const PushRequest& request,
               const PlannerOptions& options);
Plan plan_grasp(RobotModel& robot, const CollisionWorld& world, const Joints& start, const GraspRequest& request,
                const PlannerOptions& options);

// Pose of the TCP pointing straight down with its x axis along `heading` (horizontal).
Eigen::Isometry3d downward_tcp(const Eigen::Vector3d& position, const Eigen::Vector3d& heading);

// How far above the bin's floor the fingertips of a pushing hand stay.
constexpr double kPushFingertipClearanceM = 0.006;
// The lowest TCP height of a push: the fingertips (below the TCP as models/panda.xml
// has them) kPushFingertipClearanceM above the bin's floor (models/scene.xml).
double lowest_push_tcp_z();

// Where plan_push puts the TCP when the closed hand touches `contact` before pushing
// along `motion`: pointing down, a pad face on the point, never below the bin floor.
// Reposers that model a push use it too, so model and execution agree.
Eigen::Isometry3d push_contact_tcp(const Eigen::Vector3d& contact, const Eigen::Vector3d& motion);
// `motion` from `contact` with its end no lower than lowest_push_tcp_z(): the fingertips
// cannot go through the floor. Every reposer keeps its pushes so.
Eigen::Vector3d motion_above_floor(const Eigen::Vector3d& contact, Eigen::Vector3d motion);

}  // namespace exg::planners
