#include "planners/joint_planner.hpp"

#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace exg::planners {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

using Factory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

const std::map<std::string, Factory>& factories() {
  static const std::map<std::string, Factory> f{
      {"RRTConnect", [](auto si) { return std::make_shared<og::RRTConnect>(si); }},
      {"RRT", [](auto si) { return std::make_shared<og::RRT>(si); }},
      {"RRTstar", [](auto si) { return std::make_shared<og::RRTstar>(si); }},
      {"BiTRRT", [](auto si) { return std::make_shared<og::BiTRRT>(si); }},
      {"KPIECE1", [](auto si) { return std::make_shared<og::KPIECE1>(si); }},
      {"BKPIECE1", [](auto si) { return std::make_shared<og::BKPIECE1>(si); }},
      {"LBKPIECE1", [](auto si) { return std::make_shared<og::LBKPIECE1>(si); }},
      {"PRM", [](auto si) { return std::make_shared<og::PRM>(si); }},
      {"LazyPRM", [](auto si) { return std::make_shared<og::LazyPRM>(si); }},
      {"EST", [](auto si) { return std::make_shared<og::EST>(si); }},
      {"BiEST", [](auto si) { return std::make_shared<og::BiEST>(si); }},
      {"SBL", [](auto si) { return std::make_shared<og::SBL>(si); }},
  };
  return f;
}

Joints to_joints(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  Joints q;
  for (int i = 0; i < kDof; ++i) q[i] = v->values[i];
  return q;
}

bool state_valid(RobotModel& robot, const CollisionWorld& world, const Joints& q, double width, Allowed allowed,
                 std::string* what) {
  if (!robot.within_limits(q)) {
    if (what) *what = "outside the joint limits";
    return false;
  }
  robot.set(q, width);
  const auto c = world.check(robot, allowed);
  if (c.collides && what) *what = c.what;
  return !c.collides;
}

}  // namespace

std::string to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::SUCCESS: return "SUCCESS";
    case PlanStatus::NO_IK: return "NO_IK";
    case PlanStatus::START_IN_COLLISION: return "START_IN_COLLISION";
    case PlanStatus::GOAL_IN_COLLISION: return "GOAL_IN_COLLISION";
    case PlanStatus::TIMEOUT: return "TIMEOUT";
    case PlanStatus::PATH_BLOCKED: return "PATH_BLOCKED";
    case PlanStatus::INVALID_REQUEST: return "INVALID_REQUEST";
  }
  return "?";
}

std::vector<std::string> planner_names() {
  std::vector<std::string> out;
  for (const auto& [name, f] : factories()) out.push_back(name);
  return out;
}

bool motion_valid(RobotModel& robot, const CollisionWorld& world, const Joints& a, const Joints& b, double width,
                  Allowed allowed, double resolution, std::string* what) {
  double longest = 0;
  for (int i = 0; i < kDof; ++i) longest = std::max(longest, std::abs(b[i] - a[i]));
  const int steps = std::max(1, static_cast<int>(std::ceil(longest / resolution)));
  for (int k = 0; k <= steps; ++k) {
    Joints q;
    for (int i = 0; i < kDof; ++i) q[i] = a[i] + (b[i] - a[i]) * k / steps;
    if (!state_valid(robot, world, q, width, allowed, what)) return false;
  }
  return true;
}

JointPath plan_joint_path(RobotModel& robot, const CollisionWorld& world, const Joints& start, const Joints& goal,
                          const PlannerOptions& o) {
  JointPath out;
  const auto t0 = std::chrono::steady_clock::now();
  auto finish = [&](PlanStatus s, std::string msg) {
    out.status = s;
    out.message = std::move(msg);
    out.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };
  auto factory = factories().find(o.planner);
  if (factory == factories().end()) {
    std::string known;
    for (const auto& n : planner_names()) known += (known.empty() ? "" : ", ") + n;
    return finish(PlanStatus::INVALID_REQUEST, "unknown planner '" + o.planner + "' (known: " + known + ")");
  }
  std::string what;
  // An arm that pressed on something reads a hair past its limits; plan from the limit.
  Joints from = start;
  constexpr double kLimitSlack = 0.02;  // rad
  for (int i = 0; i < kDof; ++i)
    if (from[i] < robot.lower()[i] && from[i] > robot.lower()[i] - kLimitSlack) from[i] = robot.lower()[i];
    else if (from[i] > robot.upper()[i] && from[i] < robot.upper()[i] + kLimitSlack) from[i] = robot.upper()[i];
  if (!state_valid(robot, world, from, o.finger_width_m, o.allowed, &what))
    return finish(PlanStatus::START_IN_COLLISION, "start: " + what);
  if (!state_valid(robot, world, goal, o.finger_width_m, o.allowed, &what))
    return finish(PlanStatus::GOAL_IN_COLLISION, "goal: " + what);
  // The straight line is often free; no need for a planner then.
  if (motion_valid(robot, world, from, goal, o.finger_width_m, o.allowed, o.check_resolution_rad)) {
    out.waypoints = {from, goal};
    return finish(PlanStatus::SUCCESS, "");
  }

  // OMPL has one process-wide random seed, settable only before its first use:
  // plans are repeatable for the same sequence of queries in a process.
  static std::once_flag seeded;
  std::call_once(seeded, [&] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(o.seed);
  });
  auto space = std::make_shared<ob::RealVectorStateSpace>(kDof);
  ob::RealVectorBounds bounds(kDof);
  for (int i = 0; i < kDof; ++i) {
    bounds.setLow(i, robot.lower()[i]);
    bounds.setHigh(i, robot.upper()[i]);
  }
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  ss.setStateValidityChecker([&](const ob::State* s) {
    return state_valid(robot, world, to_joints(s), o.finger_width_m, o.allowed, nullptr);
  });
  // OMPL's resolution is a fraction of the space's extent; make it our joint step.
  ss.getSpaceInformation()->setStateValidityCheckingResolution(o.check_resolution_rad / space->getMaximumExtent());
  ob::ScopedState<> s(space), g(space);
  for (int i = 0; i < kDof; ++i) {
    s[i] = from[i];
    g[i] = goal[i];
  }
  ss.setStartAndGoalStates(s, g);
  ss.setPlanner(factory->second(ss.getSpaceInformation()));
  const ob::PlannerStatus status = ss.solve(o.timeout_s);
  if (status != ob::PlannerStatus::EXACT_SOLUTION)
    return finish(PlanStatus::TIMEOUT, o.planner + " found no path within " + std::to_string(o.timeout_s) + " s");
  ss.simplifySolution(std::max(0.05, o.timeout_s / 4));
  for (const ob::State* st : ss.getSolutionPath().getStates()) out.waypoints.push_back(to_joints(st));
  return finish(PlanStatus::SUCCESS, "");
}

std::vector<TimedPoint> time_parameterize(const std::vector<Joints>& wp, double dt, double scale) {
  std::vector<TimedPoint> out;
  if (wp.empty()) return out;
  out.push_back(TimedPoint{0, wp.front(), {}});
  double t0 = 0;
  for (std::size_t k = 1; k < wp.size(); ++k) {
    // The slowest joint sets the segment's duration; all joints share its profile
    // shape (a trapezoid in the path parameter s from 0 to 1).
    double T = 0, ta = 0;
    for (int i = 0; i < kDof; ++i) {
      const double d = std::abs(wp[k][i] - wp[k - 1][i]);
      const double v = scale * kMaxVelocity[i], a = scale * kMaxAcceleration[i];
      // Rest-to-rest: triangular when it never reaches v, else trapezoidal.
      const double Ti = d < v * v / a ? 2 * std::sqrt(d / a) : d / v + v / a;
      if (Ti > T) {
        T = Ti;
        ta = d < v * v / a ? Ti / 2 : v / a;
      }
    }
    if (T <= 0) continue;
    const double vs = 1.0 / (T - ta);  // peak ds/dt
    const int n = std::max(1, static_cast<int>(std::ceil(T / dt)));
    for (int j = 1; j <= n; ++j) {
      const double t = T * j / n;
      double s, sd;
      if (t < ta) {
        s = 0.5 * vs / ta * t * t;
        sd = vs / ta * t;
      } else if (t < T - ta) {
        s = 0.5 * vs * ta + vs * (t - ta);
        sd = vs;
      } else {
        const double r = T - t;
        s = 1 - 0.5 * vs / ta * r * r;
        sd = vs / ta * r;
      }
      TimedPoint p;
      p.time_from_start = t0 + t;
      for (int i = 0; i < kDof; ++i) {
        p.positions[i] = wp[k - 1][i] + s * (wp[k][i] - wp[k - 1][i]);
        p.velocities[i] = sd * (wp[k][i] - wp[k - 1][i]);
      }
      out.push_back(p);
    }
    t0 += T;
  }
  return out;
}

}  // namespace exg::planners
