#include "planners/joint_planner.hpp"

#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/RealVectorStateProjections.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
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

// OMPL's random generators draw their seeds from one process-wide sequence, so a
// plan would depend on every plan made before it in the process. Each generator a
// plan uses is seeded from the request instead: the planner's own (where it has one),
// every state sampler, and the path simplifier's. PRM is not offered: it grows its
// roadmap on a second thread, timed by the clock, so no count bounds it.
template <class P>
class Seeded : public P {
 public:
  Seeded(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : P(si) {
    if constexpr (requires { this->rng_; }) this->rng_.setLocalSeed(seed);
  }
};

class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

using Factory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&, std::uint_fast32_t seed)>;

template <class P>
Factory seeded() {
  return [](const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) { return std::make_shared<Seeded<P>>(si, seed); };
}

const std::map<std::string, Factory>& factories() {
  static const std::map<std::string, Factory> f{
      {"RRTConnect", seeded<og::RRTConnect>()}, {"RRT", seeded<og::RRT>()},
      {"RRTstar", seeded<og::RRTstar>()},       {"BiTRRT", seeded<og::BiTRRT>()},
      {"KPIECE1", seeded<og::KPIECE1>()},       {"BKPIECE1", seeded<og::BKPIECE1>()},
      {"LBKPIECE1", seeded<og::LBKPIECE1>()},   {"LazyPRM", seeded<og::LazyPRM>()},
      {"EST", seeded<og::EST>()},
      {"BiEST", seeded<og::BiEST>()},           {"SBL", seeded<og::SBL>()},
  };
  return f;
}

// The request's seed: the caller's, mixed with where the plan starts and ends, so
// two different plans of one episode do not share a random sequence.
std::uint_fast32_t request_seed(uint64_t seed, const Joints& start, const Joints& goal) {
  uint64_t h = seed ^ 0x9E3779B97F4A7C15ull;
  for (const Joints* q : {&start, &goal})
    for (double v : *q) {
      h ^= std::hash<double>{}(v) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    }
  return static_cast<std::uint_fast32_t>(h ^ (h >> 32));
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
  const double fingers = o.finger_width_m.value_or(robot.gripper().stroke_m);
  // An arm that pressed on something reads a hair past its limits; plan from the limit.
  Joints from = start;
  constexpr double kLimitSlack = 0.02;  // rad
  for (int i = 0; i < kDof; ++i)
    if (from[i] < robot.lower()[i] && from[i] > robot.lower()[i] - kLimitSlack) from[i] = robot.lower()[i];
    else if (from[i] > robot.upper()[i] && from[i] < robot.upper()[i] + kLimitSlack) from[i] = robot.upper()[i];
  if (!state_valid(robot, world, from, fingers, o.allowed, &what))
    return finish(PlanStatus::START_IN_COLLISION, "start: " + what);
  if (!state_valid(robot, world, goal, fingers, o.allowed, &what))
    return finish(PlanStatus::GOAL_IN_COLLISION, "goal: " + what);
  // The straight line is often free; no need for a planner then.
  if (motion_valid(robot, world, from, goal, fingers, o.allowed, o.check_resolution_rad)) {
    out.waypoints = {from, goal};
    return finish(PlanStatus::SUCCESS, "");
  }

  static std::once_flag once;
  std::call_once(once, [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    // What no request seeds (KPIECE's discretisation) at least starts from a fixed
    // seed, so it repeats for the same sequence of plans in a process.
    ompl::RNG::setSeed(1);
  });
  const std::uint_fast32_t seed = request_seed(o.seed, from, goal);
  auto space = std::make_shared<ob::RealVectorStateSpace>(kDof);
  ob::RealVectorBounds bounds(kDof);
  for (int i = 0; i < kDof; ++i) {
    bounds.setLow(i, robot.lower()[i]);
    bounds.setHigh(i, robot.upper()[i]);
  }
  space->setBounds(bounds);
  // A fixed projection for the planners that use one (the KPIECE family, SBL):
  // OMPL's default for seven dimensions is a random one.
  space->registerDefaultProjection(
      std::make_shared<ob::RealVectorOrthogonalProjectionEvaluator>(space.get(), std::vector<unsigned>{0, 1, 3}));
  // Every sampler the plan allocates, in the order it allocates them.
  auto samplers = std::make_shared<std::uint_fast32_t>(seed);
  space->setStateSamplerAllocator([samplers](const ob::StateSpace* sp) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(sp, ++*samplers);
  });
  og::SimpleSetup ss(space);
  ss.setStateValidityChecker([&, fingers](const ob::State* s) {
    return state_valid(robot, world, to_joints(s), fingers, o.allowed, nullptr);
  });
  // OMPL's resolution is a fraction of the space's extent; make it our joint step.
  ss.getSpaceInformation()->setStateValidityCheckingResolution(o.check_resolution_rad / space->getMaximumExtent());
  ob::ScopedState<> s(space), g(space);
  for (int i = 0; i < kDof; ++i) {
    s[i] = from[i];
    g[i] = goal[i];
  }
  ss.setStartAndGoalStates(s, g);
  ss.setPlanner(factory->second(ss.getSpaceInformation(), seed));
  // Bounded by iterations, which repeat on any load; the clock is only a safety net
  // (a plan it stops depends on the load, and says so).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout_s);
  bool clock_stopped = false;
  auto bounded = [&](int max_calls, int& calls) {
    return ob::PlannerTerminationCondition([&, max_calls] {
      if (++calls > max_calls) return true;
      clock_stopped = std::chrono::steady_clock::now() > deadline;
      return clock_stopped;
    });
  };
  const ob::PlannerStatus status = ss.solve(bounded(std::max(1, o.max_iterations), out.iterations));
  if (status != ob::PlannerStatus::EXACT_SOLUTION)
    return finish(PlanStatus::TIMEOUT, o.planner + " found no path within " +
                                           (clock_stopped ? std::to_string(o.timeout_s) + " s (the safety net: depends on the load)"
                                                          : std::to_string(o.max_iterations) + " iterations"));
  og::PathGeometric& path = ss.getSolutionPath();
  int simplify_calls = 0;
  SeededSimplifier(ss.getSpaceInformation(), seed ^ 0x5bd1e995u).simplify(path, bounded(std::max(1, o.simplify_iterations), simplify_calls));
  for (const ob::State* st : path.getStates()) out.waypoints.push_back(to_joints(st));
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
