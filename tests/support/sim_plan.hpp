// Runs planners' plans in the simulated world directly, for tests and benchmarks
// that exercise planning and physics together without DDS.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "components/sim/commands.hpp"
#include "planners/joint_planner.hpp"
#include "planners/primitives.hpp"

namespace exg::testing {

// Called every `period_s` of sim time while a trajectory segment runs, with the
// segment and the time into it.
struct SegmentObserver {
  double period_s = 0;
  std::function<void(const planners::Segment&, double t_s)> observe;
};

// Runs `segments` in turn; empty, or the label and reason of the first that stops early.
inline std::string run_segments(sim::World& world, const std::vector<planners::Segment>& segments,
                                const SegmentObserver& observer = {}) {
  for (const auto& seg : segments) {
    sim::ExecOptions o;
    sim::ExecResult r;
    if (seg.kind == planners::Segment::Kind::gripper) {
      r = sim::run_gripper(world, seg.gripper_width_m, world.gripper().grip_force_N, o);
    } else {
      std::vector<sim::TrajectoryPoint> pts;
      for (const auto& p : seg.points) pts.push_back({p.time_from_start, p.positions, p.velocities, true});
      if (seg.goal_tolerance_rad > 0) o.goal_tolerance_rad = seg.goal_tolerance_rad;
      if (observer.observe) {
        const double t0 = world.time();
        o.observe_period_s = observer.period_s;
        o.observer = [&] { observer.observe(seg, world.time() - t0); };
      }
      r = sim::run_trajectory(world, pts, o);
    }
    if (!r.ok) return seg.label + ": " + r.abort_reason;
  }
  return "";
}

inline planners::Joints arm_joints(const sim::World& world) {
  const sim::JointVector q = world.robot_state().q;
  planners::Joints out;
  std::copy(q.begin(), q.end(), out.begin());
  return out;
}

// Straight up off whatever the hand touches, then a planned move to the home pose
// (out of the cameras' view); empty, or why not.
inline std::string return_home(sim::World& world, planners::RobotModel& robot, planners::CollisionWorld& scene) {
  sim::ExecOptions up;
  up.max_contact_force_N = 0;
  const double z[3] = {0, 0, 1};
  sim::run_push(world, z, 0.06, 0.08, up);
  scene.clear_object();
  planners::Joints home;
  std::copy(sim::kHomeJoints.begin(), sim::kHomeJoints.end(), home.begin());
  const auto path = planners::plan_joint_path(robot, scene, arm_joints(world), home, {});
  if (path.status != planners::PlanStatus::SUCCESS) return path.message;
  return run_segments(world, {{planners::Segment::Kind::trajectory, "return", planners::time_parameterize(path.waypoints), 0, 0}});
}

}  // namespace exg::testing
