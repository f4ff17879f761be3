// Collision-free joint-space paths with OMPL, and their timing. Validity is FCL
// collision plus joint limits, checked densely along every motion; paths are
// shortcut and then timed within the Panda's velocity and acceleration limits.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "planners/collision_world.hpp"
#include "planners/robot_model.hpp"

namespace exg::planners {

// Why a plan has no trajectory. Never a silent empty path.
enum class PlanStatus { SUCCESS, NO_IK, START_IN_COLLISION, GOAL_IN_COLLISION, TIMEOUT, PATH_BLOCKED, INVALID_REQUEST };
std::string to_string(PlanStatus s);

struct TimedPoint {
  double time_from_start = 0;
  Joints positions{};
  Joints velocities{};
};

struct PlannerOptions {
  std::string planner = "RRTConnect";  // any OMPL geometric planner, see planner_names()
  int max_iterations = 4000;           // planner iterations: the bound that repeats on any load
  int simplify_iterations = 40;        // checks of the path simplifier's termination condition
  double timeout_s = 60.0;             // a safety net only: a plan it stops depends on the load
  double check_resolution_rad = 0.01;  // longest joint step between collision checks
  std::optional<double> finger_width_m;  // fingers as they are during the motion; unset: fully open
  Allowed allowed = Allowed::nothing;
  uint64_t seed = 1;                   // IK restarts and, mixed with start and goal, every OMPL sampler
};

struct JointPath {
  PlanStatus status = PlanStatus::INVALID_REQUEST;
  std::string message;
  std::vector<Joints> waypoints;  // start first, goal last
  double planning_time_s = 0;
  int iterations = 0;             // of the planner (0: the straight line was free)
};

std::vector<std::string> planner_names();

// Plans from `start` to `goal`. @returns START_IN_COLLISION / GOAL_IN_COLLISION
// naming the colliding pair, TIMEOUT, INVALID_REQUEST (unknown planner, limits).
JointPath plan_joint_path(RobotModel& robot, const CollisionWorld& world, const Joints& start, const Joints& goal,
                          const PlannerOptions& options);

// True when the straight joint-space motion a -> b is collision-free at `resolution`.
bool motion_valid(RobotModel& robot, const CollisionWorld& world, const Joints& a, const Joints& b,
                  double finger_width_m, Allowed allowed, double resolution_rad, std::string* what = nullptr);

// Rest-to-rest trapezoidal timing of each segment (every joint within its velocity
// and acceleration limit, all joints arriving together), sampled every `dt_s`.
std::vector<TimedPoint> time_parameterize(const std::vector<Joints>& waypoints, double dt_s = 0.02,
                                          double velocity_scale = 0.5);

}  // namespace exg::planners
