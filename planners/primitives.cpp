#include "planners/primitives.hpp"

#include <chrono>
#include <cmath>

#include "planners/scene_facts.hpp"

namespace exg::planners {

namespace {

constexpr double kContactTolerance = 0.08;  // rad, for segments that press on the object

using Clock = std::chrono::steady_clock;

struct Goal {
  PlanStatus status;
  std::string message;
  Joints q{};
};

// A collision-free IK solution for `target`, or why there is none.
Goal solve_goal(RobotModel& robot, const CollisionWorld& world, const Eigen::Isometry3d& target, const Joints& seed,
                double width, Allowed allowed, uint64_t rng_seed) {
  bool any = false;
  std::string what;
  for (const Joints& s : {seed, RobotModel::kHome}) {
    for (int attempt = 0; attempt < 4; ++attempt) {
      IkOptions o;
      o.seed = rng_seed + attempt;
      o.restarts = attempt == 0 ? 0 : 10;
      auto q = robot.inverse(target, s, o);
      if (!q) continue;
      any = true;
      robot.set(*q, width);
      const auto c = world.check(robot, allowed);
      if (!c.collides) return {PlanStatus::SUCCESS, "", *q};
      what = c.what;
    }
  }
  if (!any) return {PlanStatus::NO_IK, "no inverse kinematics for the target pose", {}};
  return {PlanStatus::GOAL_IN_COLLISION, "every IK solution collides: " + what, {}};
}

// Straight TCP line from the pose of `q0` to `to`, as IK samples; timed at `speed`.
Goal straight_line(RobotModel& robot, const CollisionWorld& world, const Joints& q0, const Eigen::Isometry3d& to,
                   double width, Allowed allowed, double speed, const StraightOptions& so, Segment& seg) {
  robot.set(q0, width);
  const Eigen::Isometry3d from = robot.tcp();
  const double length = (to.translation() - from.translation()).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(length / so.step_m)));
  const Eigen::Quaterniond qa(from.linear()), qb(to.linear());
  Joints q = q0;
  std::vector<Joints> samples{q0};
  for (int k = 1; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = from.translation() + s * (to.translation() - from.translation());
    T.linear() = qa.slerp(s, qb).toRotationMatrix();
    IkOptions o;
    o.restarts = 0;  // stay on the branch of the previous sample
    auto next = robot.inverse(T, q, o);
    if (!next) return {PlanStatus::NO_IK, "no IK " + std::to_string(k) + "/" + std::to_string(n) + " along the " + seg.label, {}};
    for (int i = 0; i < kDof; ++i)
      if (std::abs((*next)[i] - q[i]) > so.max_joint_jump_rad)
        return {PlanStatus::PATH_BLOCKED, "the " + seg.label + " needs a joint jump (singularity or limit)", {}};
    robot.set(*next, width);
    const auto c = world.check(robot, allowed);
    if (c.collides) return {PlanStatus::PATH_BLOCKED, "the " + seg.label + " is blocked: " + c.what, {}};
    q = *next;
    samples.push_back(q);
  }
  // Constant Cartesian speed; slower where a joint would exceed half its limit.
  double t = 0;
  seg.points.push_back(TimedPoint{0, samples.front(), {}});
  for (std::size_t k = 1; k < samples.size(); ++k) {
    double dt = (length / n) / speed;
    for (int i = 0; i < kDof; ++i)
      dt = std::max(dt, std::abs(samples[k][i] - samples[k - 1][i]) / (0.5 * kMaxVelocity[i]));
    t += dt;
    TimedPoint p;
    p.time_from_start = t;
    p.positions = samples[k];
    seg.points.push_back(p);
  }
  // Velocities by central differences, zero at both ends.
  for (std::size_t k = 1; k + 1 < seg.points.size(); ++k)
    for (int i = 0; i < kDof; ++i)
      seg.points[k].velocities[i] = (seg.points[k + 1].positions[i] - seg.points[k - 1].positions[i]) /
                                    (seg.points[k + 1].time_from_start - seg.points[k - 1].time_from_start);
  return {PlanStatus::SUCCESS, "", q};
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Completes `plan` with its status and planning time; a failed plan has no segments.
Plan finish(Plan& plan, PlanStatus s, std::string message, Clock::time_point started) {
  plan.status = s;
  plan.message = std::move(message);
  if (s != PlanStatus::SUCCESS) plan.segments.clear();
  plan.planning_time_s = std::chrono::duration<double>(Clock::now() - started).count();
  return plan;
}

}  // namespace

Eigen::Isometry3d downward_tcp(const Eigen::Vector3d& position, const Eigen::Vector3d& heading) {
  Eigen::Vector3d x(heading.x(), heading.y(), 0);
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d z(0, 0, -1);
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.linear().col(0) = x;
  X_WT.linear().col(1) = z.cross(x);
  X_WT.linear().col(2) = z;
  X_WT.translation() = position;
  return X_WT;
}

double lowest_push_tcp_z() {
  static const double z = [] {
    const GripperFacts& g = default_gripper();
    const double fingertips_below_tcp = g.pad_length_m / 2 - g.pad_centre_above_tcp_m;
    // To the micrometre, as the model files write their numbers: the sum leaves ulps.
    return std::round((default_scene().bin.floor_z + fingertips_below_tcp + kPushFingertipClearanceM) * 1e6) / 1e6;
  }();
  return z;
}

Eigen::Isometry3d push_contact_tcp(const Eigen::Vector3d& contact, const Eigen::Vector3d& motion) {
  Eigen::Vector3d heading(motion.x(), motion.y(), 0);
  // A vertical push has no horizontal heading: any pad orientation will do.
  if (heading.norm() < 1e-6) heading = Eigen::Vector3d::UnitX();
  heading.normalize();
  // The closed hand pushes with a pad's outer face, half a pad's width in front of the TCP axis.
  Eigen::Vector3d at = contact - default_gripper().pad_width_m / 2 * heading;
  at.z() = std::max(contact.z(), lowest_push_tcp_z());
  return downward_tcp(at, heading);
}

Eigen::Vector3d motion_above_floor(const Eigen::Vector3d& contact, Eigen::Vector3d motion) {
  const double start_z = push_contact_tcp(contact, motion).translation().z();
  motion.z() = std::max(motion.z(), lowest_push_tcp_z() - start_z);
  return motion;
}

Plan plan_push(RobotModel& robot, const CollisionWorld& world, const Joints& start, const PushRequest& r,
               const PlannerOptions& options) {
  const auto t0 = Clock::now();
  Plan plan;
  auto done = [&](PlanStatus s, std::string msg) { return finish(plan, s, std::move(msg), t0); };
  if (!finite(r.contact) || !finite(r.normal) || !finite(r.motion) || r.normal.norm() < 1e-9 || r.motion.norm() < 1e-6)
    return done(PlanStatus::INVALID_REQUEST, "push needs a finite contact point, a non-zero normal and a non-zero motion");
  if (r.motion.norm() > 0.5) return done(PlanStatus::INVALID_REQUEST, "push motion longer than 0.5 m");
  // The closed hand pushes with its pad faces: x axis along the horizontal push.
  const Eigen::Isometry3d X_WT_contact = push_contact_tcp(r.contact, r.motion);
  Eigen::Isometry3d X_WT_pre = X_WT_contact;
  X_WT_pre.translation() += r.standoff_m * r.normal.normalized();
  Eigen::Isometry3d X_WT_end = X_WT_contact;
  X_WT_end.translation() += r.motion;
  constexpr double kClosed = 0.0;

  const Goal g = solve_goal(robot, world, X_WT_pre, start, kClosed, Allowed::nothing, options.seed);
  if (g.status != PlanStatus::SUCCESS) return done(g.status, "pre-contact pose: " + g.message);
  PlannerOptions free = options;
  free.finger_width_m = kClosed;
  free.allowed = Allowed::nothing;
  const JointPath path = plan_joint_path(robot, world, start, g.q, free);
  if (path.status != PlanStatus::SUCCESS) return done(path.status, "approach: " + path.message);
  plan.segments.push_back({Segment::Kind::gripper, "close", {}, kClosed});
  plan.segments.push_back({Segment::Kind::trajectory, "approach", time_parameterize(path.waypoints), 0});

  Segment to_contact{Segment::Kind::trajectory, "move to contact", {}, 0};
  const Goal c = straight_line(robot, world, g.q, X_WT_contact, kClosed, Allowed::fingertips_on_object, r.speed_mps, {},
                               to_contact);
  if (c.status != PlanStatus::SUCCESS) return done(c.status, c.message);
  to_contact.goal_tolerance_rad = kContactTolerance;
  plan.segments.push_back(std::move(to_contact));
  // The push moves the object, so where it was says nothing about the hand from here
  // on: the push and the retreat are checked against the scene alone.
  Segment push{Segment::Kind::trajectory, "push", {}, 0};
  const Goal p = straight_line(robot, world, c.q, X_WT_end, kClosed, Allowed::object_ignored, r.speed_mps, {}, push);
  if (p.status != PlanStatus::SUCCESS) return done(p.status, p.message);
  push.goal_tolerance_rad = kContactTolerance;
  plan.segments.push_back(std::move(push));
  if (r.retreat_m > 0) {
    // Up and off the object.
    Eigen::Isometry3d X_WT_away = X_WT_end;
    X_WT_away.translation().z() += r.retreat_m;
    Segment retreat{Segment::Kind::trajectory, "retreat", {}, 0};
    const Goal a = straight_line(robot, world, p.q, X_WT_away, kClosed, Allowed::object_ignored, r.speed_mps, {}, retreat);
    if (a.status != PlanStatus::SUCCESS) return done(a.status, a.message);
    retreat.goal_tolerance_rad = kContactTolerance;
    plan.segments.push_back(std::move(retreat));
  }
  return done(PlanStatus::SUCCESS, "");
}

Plan plan_grasp(RobotModel& robot, const CollisionWorld& world, const Joints& start, const GraspRequest& r,
                const PlannerOptions& options) {
  const auto t0 = Clock::now();
  Plan plan;
  auto done = [&](PlanStatus s, std::string msg) { return finish(plan, s, std::move(msg), t0); };
  if (!r.tcp.matrix().allFinite() || !(r.opening_m > 0 && r.opening_m <= robot.gripper().stroke_m) || !(r.approach_m >= 0) ||
      !(r.lift_m >= 0))
    return done(PlanStatus::INVALID_REQUEST, "grasp needs a finite pose, an opening in (0, " +
                                                 std::to_string(robot.gripper().stroke_m) +
                                                 "] m (the stroke) and non-negative distances");
  Eigen::Isometry3d X_WT_pre = r.tcp;
  X_WT_pre.translation() -= r.approach_m * r.tcp.linear().col(2);
  Eigen::Isometry3d X_WT_lifted = r.tcp;
  X_WT_lifted.translation().z() += r.lift_m;

  const Goal g = solve_goal(robot, world, X_WT_pre, start, r.opening_m, Allowed::nothing, options.seed);
  if (g.status != PlanStatus::SUCCESS) return done(g.status, "pre-grasp pose: " + g.message);
  PlannerOptions free = options;
  free.finger_width_m = r.opening_m;
  free.allowed = Allowed::nothing;
  const JointPath path = plan_joint_path(robot, world, start, g.q, free);
  if (path.status != PlanStatus::SUCCESS) return done(path.status, "to pre-grasp: " + path.message);
  plan.segments.push_back({Segment::Kind::gripper, "open", {}, r.opening_m});
  plan.segments.push_back({Segment::Kind::trajectory, "to pre-grasp", time_parameterize(path.waypoints), 0});

  Segment approach{Segment::Kind::trajectory, "approach", {}, 0};
  const Goal a = straight_line(robot, world, g.q, r.tcp, r.opening_m, Allowed::fingertips_on_object, r.speed_mps, {},
                               approach);
  if (a.status != PlanStatus::SUCCESS) return done(a.status, a.message);
  approach.goal_tolerance_rad = kContactTolerance;
  plan.segments.push_back(std::move(approach));
  plan.segments.push_back({Segment::Kind::gripper, "close", {}, 0.0});
  Segment lift{Segment::Kind::trajectory, "lift", {}, 0};
  const Goal l = straight_line(robot, world, a.q, X_WT_lifted, 0.0, Allowed::object_ignored, r.speed_mps, {}, lift);
  if (l.status != PlanStatus::SUCCESS) return done(l.status, l.message);
  lift.goal_tolerance_rad = kContactTolerance;  // the load sags the arm a little
  plan.segments.push_back(std::move(lift));
  return done(PlanStatus::SUCCESS, "");
}

}  // namespace exg::planners
