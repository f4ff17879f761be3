// What the sim executes: timed joint trajectories, straight Cartesian pushes and
// gripper moves. Each runs the world's physics until done or aborted and says why
// it stopped. No DDS.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "components/sim/world.hpp"

namespace exg::sim {

struct TrajectoryPoint {
  double time_from_start = 0;  // s
  JointVector positions{};
  JointVector velocities{};    // used when `has_velocities`
  bool has_velocities = false;
};

struct ExecOptions {
  double goal_tolerance_rad = 0.02;  // every joint within this of the last point
  double settle_s = 1.0;             // time allowed after the last point to get there
  double max_contact_force_N = 0;    // abort above this robot contact force (0: no limit)
  bool real_time = false;            // pace physics to the wall clock
  double observe_period_s = 0.02;    // how often `observer` is called, in sim time
  std::function<void()> observer;    // e.g. publishes robot state; may be empty
};

struct ExecResult {
  bool ok = false;
  std::string abort_reason;  // empty when ok
  double sim_duration_s = 0;
  double max_contact_force_N = 0;
};

// Empty when `points` is a valid trajectory for `world`, else why not: no points,
// NaN or Inf, times not increasing, positions outside the joint limits, or a first
// point at t = 0 away from where the arm is.
std::string validate_trajectory(const World& world, const std::vector<TrajectoryPoint>& points);

// Follows `points` (cubic between points with velocities, linear otherwise).
ExecResult run_trajectory(World& world, const std::vector<TrajectoryPoint>& points, const ExecOptions& options);

// Moves the TCP `distance_m` along `direction` (normalised here) at `speed_mps`,
// orientation held, stopping when the robot's contact force exceeds
// `options.max_contact_force_N` ("force_limit") or the TCP falls behind ("blocked").
ExecResult run_push(World& world, const double direction[3], double distance_m, double speed_mps,
                    const ExecOptions& options);

// Opens or closes the fingers to `width_m` with at most `force_N` and waits until
// they stop moving.
ExecResult run_gripper(World& world, double width_m, double force_N, const ExecOptions& options);

}  // namespace exg::sim
