// Plan time and success of push and grasp queries in the bin scene, for several
// OMPL planners side by side on the same queries.
//   exg_bench_planners [N=200] [PLANNER...]   (default planners: RRTConnect KPIECE1)
// Push queries: the benchmark's own episodes (sample_episode), pushing the side face
// with the most room in front of it, 6 cm. Grasp queries: boxes of the same sizes
// standing on a long side, grasped top-down across their thickness. Every query
// starts from a random collision-free arm configuration above the table.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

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

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 200;
  std::vector<std::string> planners;
  for (int i = 2; i < argc; ++i) planners.push_back(argv[i]);
  if (planners.empty()) planners = {"RRTConnect", "KPIECE1"};

  RobotModel robot(EXG_SOURCE_DIR "/models/panda.xml");
  CollisionWorld world(EXG_SOURCE_DIR "/models/scene.xml");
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

  std::printf("%d queries (%d push, %d grasp), 1 s planning limit per free-space motion\n\n", n, (n + 1) / 2, n / 2);
  std::printf("%-12s %-6s %9s %12s %12s   %s\n", "planner", "query", "success", "median ms", "p95 ms", "failures");
  for (const auto& name : planners) {
    for (const bool push : {true, false}) {
      std::vector<double> times;
      int ok = 0, total = 0;
      std::map<std::string, int> failures;
      for (std::size_t k = 0; k < queries.size(); ++k) {
        const Query& q = queries[k];
        if (q.push != push) continue;
        ++total;
        world.set_object(q.box);
        PlannerOptions o;
        o.planner = name;
        o.timeout_s = 1.0;
        o.seed = k + 1;
        const Plan p = push ? plan_push(robot, world, q.start, q.push_request, o)
                            : plan_grasp(robot, world, q.start, q.grasp_request, o);
        times.push_back(1000 * p.planning_time_s);
        if (p.ok()) ++ok;
        else ++failures[to_string(p.status)];
      }
      std::string why;
      for (const auto& [s, c] : failures) why += s + " " + std::to_string(c) + "  ";
      std::printf("%-12s %-6s %8.1f%% %12.1f %12.1f   %s\n", name.c_str(), push ? "push" : "grasp", 100.0 * ok / total,
                  pct(times, 0.5), pct(times, 0.95), why.c_str());
    }
  }
  return 0;
}
