// Plan time and success of push and grasp queries in the bin scene, for several
// OMPL planners side by side on the same queries (1 s limit per free-space motion).
// One benchmark run plans every query once; the figures are the median over runs of
// each run's median plan time and success rate.
//   exg_bench_planners [--json PATH] [Google Benchmark flags]
// Push queries: the benchmark's own episodes (sample_episode), pushing the side face
// with the most room in front of it, 6 cm. Grasp queries: boxes of the same sizes
// standing on a long side, grasped top-down across their thickness. Every query
// starts from a random collision-free arm configuration above the table.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "bench/gbench.hpp"
#include "bench/rows.hpp"

#include "components/sim/episode.hpp"
#include "planners/primitives.hpp"

using namespace exg;
using namespace exg::planners;

namespace {

struct Query {
  bool push;
  ObjectBox box;
  PushRequest push_request;
  GraspRequest grasp_request;
  Joints start;
};

double pct(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * (v.size() - 1))];
}

Eigen::Isometry3d yawed(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

}  // namespace

namespace {

constexpr int kQueries = 40;  // half push, half grasp

std::vector<Query> make_queries(int n, RobotModel& robot, CollisionWorld& world);

struct Setup {
  RobotModel robot{EXG_SOURCE_DIR "/models/panda.xml"};
  CollisionWorld world{EXG_SOURCE_DIR "/models/scene.xml"};
  std::vector<Query> queries = make_queries(kQueries, robot, world);
};

std::vector<Query> make_queries(int n, RobotModel& robot, CollisionWorld& world) {
  std::mt19937_64 rng(2026);
  std::vector<Query> queries;
  for (int k = 0; k < n; ++k) {
    Query q;
    q.push = k % 2 == 0;
    const auto e = sim::sample_episode(static_cast<uint64_t>(k));
    if (q.push) {
      q.box.size = {e.size[0], e.size[1], e.size[2]};
      q.box.pose = yawed(e.position[0], e.position[1], 0.01 + e.size[2] / 2, e.yaw);
      double best = -1;
      for (int f = 0; f < 4; ++f) {
        const double a = e.yaw + f * M_PI / 2, half = (f % 2 ? e.size[1] : e.size[0]) / 2;
        const Eigen::Vector3d u(std::cos(a), std::sin(a), 0);
        const Eigen::Vector3d c = q.box.pose.translation() + half * u;
        double room = 1e9;
        if (u.x() > 1e-6) room = std::min(room, (0.715 - c.x()) / u.x());
        if (u.x() < -1e-6) room = std::min(room, (0.285 - c.x()) / u.x());
        if (u.y() > 1e-6) room = std::min(room, (0.26 - c.y()) / u.y());
        if (u.y() < -1e-6) room = std::min(room, (-0.26 - c.y()) / u.y());
        if (room > best) {
          best = room;
          q.push_request.contact = c;
          q.push_request.normal = u;
          q.push_request.motion = -0.06 * u;
        }
      }
    } else {
      // Standing on a long side: thickness e.size[2] across the fingers.
      std::uniform_real_distribution<double> off(-0.08, 0.08), yaw(-M_PI, M_PI);
      const double height = e.size[1];
      q.box.size = {e.size[0], e.size[2], height};
      const double th = yaw(rng);
      q.box.pose = yawed(0.5 + off(rng), off(rng), 0.01 + height / 2, th);
      const Eigen::Vector3d top = q.box.pose.translation() + Eigen::Vector3d(0, 0, height / 2 - 0.02);
      q.grasp_request.tcp = downward_tcp(top, Eigen::Vector3d(std::cos(th), std::sin(th), 0));
      q.grasp_request.opening_m = 0.08;
    }
    world.set_object(q.box);
    for (int attempt = 0; attempt < 100000; ++attempt) {
      Joints s;
      for (int i = 0; i < kDof; ++i) {
        std::uniform_real_distribution<double> u(robot.lower()[i], robot.upper()[i]);
        s[i] = u(rng);
      }
      robot.set(s);
      const Eigen::Vector3d t = robot.tcp().translation();
      if (t.x() < 0.2 || t.z() < 0.15) continue;
      if (world.check(robot, Allowed::nothing).collides) continue;
      q.start = s;
      break;
    }
    queries.push_back(q);
  }
  return queries;

}

Setup& setup() {
  static Setup s;
  return s;
}

void BM_plan(benchmark::State& state, const std::string& planner, bool push) {
  Setup& s = setup();
  std::vector<double> times;
  int ok = 0, total = 0, run = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < s.queries.size(); ++k) {
      const Query& q = s.queries[k];
      if (q.push != push) continue;
      ++total;
      s.world.set_object(q.box);
      PlannerOptions o;
      o.planner = planner;
      o.timeout_s = 1.0;
      o.seed = 1000 * run + k + 1;
      const Plan p = push ? plan_push(s.robot, s.world, q.start, q.push_request, o)
                          : plan_grasp(s.robot, s.world, q.start, q.grasp_request, o);
      times.push_back(1000 * p.planning_time_s);
      ok += p.ok();
    }
    ++run;
  }
  state.counters["median_ms"] = pct(times, 0.5);
  state.counters["p95_ms"] = pct(times, 0.95);
  state.counters["success_pct"] = 100.0 * ok / total;
}

const std::vector<std::string> kPlanners{"RRTConnect", "BiTRRT", "KPIECE1", "BKPIECE1", "LBKPIECE1"};

}  // namespace

int main(int argc, char** argv) {
  for (const auto& planner : kPlanners)
    for (const bool push : {true, false})
      benchmark::RegisterBenchmark((planner + (push ? "/push" : "/grasp")).c_str(),
                                   [planner, push](benchmark::State& st) { BM_plan(st, planner, push); })
          ->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
  std::string json;
  const auto m = bench::run_benchmarks(argc, argv, 3, json);
  std::vector<bench::Row> rows;
  for (const auto& planner : kPlanners)
    for (const std::string kind : {"push", "grasp"}) {
      const auto it = m.find(planner + "/" + kind);
      if (it == m.end()) continue;  // filtered out
      const auto& c = it->second.counters;
      char note[96];
      std::snprintf(note, sizeof note, "p95 %.0f ms, %.0f%% planned", c.at("p95_ms"), c.at("success_pct"));
      rows.push_back({planner + ", " + kind + " query (" + std::to_string(kQueries / 2) + ")", c.at("median_ms"),
                      "ms", "", NAN, {}, {}, {}, {}, note});
    }
  bench::append_rows(json, "planners", rows);
  return 0;
}
