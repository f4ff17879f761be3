// exg_push_replay: makes one seed's pushes from an `exg eval` results file again, in the
// sim in process (no DDS), and prints every quarter second of each push what the robot
// touches and how hard, the box's tilt and the arm's joint torques against their limits.
// For looking into why a push was blocked: a joint at its torque limit says the arm, not
// the box, gave out. The plans are made against the true box, where the system planned
// against perception's, so a replay can part from the episode after a few steps.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "components/sim/commands.hpp"
#include "components/sim/episode.hpp"
#include "components/sim/world.hpp"
#include "planners/gripper_facts.hpp"
#include "planners/primitives.hpp"
#include "planners/scene_facts.hpp"
#include "tests/support/sim_plan.hpp"

namespace {

using namespace exg;

double tilt_deg(const sim::BoxTruth& b) {
  const double x = b.quaternion[1], y = b.quaternion[2];
  return std::acos(std::min(1.0, std::abs(1 - 2 * (x * x + y * y)))) * 180 / M_PI;
}

Eigen::Isometry3d pose_of(const sim::BoxTruth& b) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(b.position[0], b.position[1], b.position[2]);
  X.linear() = Eigen::Quaterniond(b.quaternion[0], b.quaternion[1], b.quaternion[2], b.quaternion[3]).toRotationMatrix();
  return X;
}

// One line: the time into the segment, the box's tilt, the TCP, each touching pair's
// normal force, and the joint torques (a * marks one at its limit).
void report(const sim::World& world, const std::string& label, double t) {
  const mjModel* m = world.model();
  const mjData* d = world.data();
  const auto box = world.box_truth();
  const auto arm = world.robot_state();
  std::printf("  %-16s %5.2f s  tilt %3.0f deg  tcp %.3f %.3f %.3f  |", label.c_str(), t, tilt_deg(box),
              arm.ee_position[0], arm.ee_position[1], arm.ee_position[2]);
  std::map<std::string, double> pairs;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    const char* a = mj_id2name(m, mjOBJ_GEOM, c.geom1);
    const char* b = mj_id2name(m, mjOBJ_GEOM, c.geom2);
    pairs[std::string(a ? a : "?") + "/" + (b ? b : "?")] += std::abs(f[0]);
  }
  for (const auto& [pair, f] : pairs)
    if (f > 0.5) std::printf(" %s %.0f N", pair.c_str(), f);
  std::printf("  | torques");
  for (int i = 0; i < sim::kArmDof; ++i) {
    const double tau = d->actuator_force[i];
    std::printf(" %.0f%s", tau, std::abs(tau) >= sim::World::kTorqueLimits[i] - 1e-6 ? "*" : "");
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Replays one seed's pushes from an exg eval results file in the sim, printing contacts and torques"};
  std::string results, variation;
  uint64_t seed = 0;
  double period_s = 0.25, standoff_m = 0.05, speed_mps = 0.08;
  app.add_option("results", results, "exg eval results file (JSON lines)")->required()->check(CLI::ExistingFile);
  app.add_option("seed", seed, "the episode's seed")->required();
  app.add_option("--variation", variation, "the variation's parameter file (bringup/params/variations/NAME.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--period", period_s, "seconds of sim time between lines")->capture_default_str();
  app.add_option("--standoff", standoff_m, "the executive's push_standoff_m")->capture_default_str();
  app.add_option("--speed", speed_mps, "the executive's push_speed_mps")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  nlohmann::json episode;
  std::ifstream in(results);
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line);
    if (j.contains("seed") && j["seed"].get<uint64_t>() == seed) episode = std::move(j);
  }
  if (episode.is_null()) {
    std::fprintf(stderr, "exg_push_replay: no episode of seed %llu in %s\n", static_cast<unsigned long long>(seed),
                 results.c_str());
    return 1;
  }
  sim::World world(planners::kSceneFile);
  world.reset(sim::sample_episode(seed, sim::load_episode_ranges(variation)));
  sim::BoxTruth box = world.box_truth();
  const auto& size = episode["box_size"];
  if (std::abs(box.size[0] - size[0].get<double>()) > 1e-6 || std::abs(box.size[1] - size[1].get<double>()) > 1e-6) {
    std::fprintf(stderr, "exg_push_replay: seed %llu's box is not the results' (another --variation?)\n",
                 static_cast<unsigned long long>(seed));
    return 1;
  }
  std::printf("seed %llu: box %.3f x %.3f x %.3f m, %.2f kg, %s\n", static_cast<unsigned long long>(seed), box.size[0],
              box.size[1], box.size[2], box.mass, episode.value("placement", "").c_str());
  planners::RobotModel robot(planners::kRobotFile);
  planners::CollisionWorld scene(planners::kSceneFile);
  int step = 0;
  for (const auto& a : episode["actions"]) {
    ++step;
    const std::string recorded = a.value("outcome", "");
    if (recorded == "no_action" || recorded == "plan_failed") continue;
    box = world.box_truth();
    scene.set_object({pose_of(box), Eigen::Vector3d(box.size[0], box.size[1], box.size[2])});
    planners::PushRequest push;
    for (int i = 0; i < 3; ++i) {
      push.contact(i) = a["contact"][i];
      push.normal(i) = a["normal"][i];
      push.motion(i) = a["motion"][i];
    }
    push.standoff_m = standoff_m;
    push.speed_mps = speed_mps;
    const planners::Plan plan = planners::plan_push(robot, scene, testing::arm_joints(world), push, {});
    std::printf("step %d (%s in the episode): motion %.3f %.3f %.3f m, plan %s\n", step, recorded.c_str(),
                push.motion.x(), push.motion.y(), push.motion.z(), plan.ok() ? "ok" : plan.message.c_str());
    if (!plan.ok()) continue;
    const std::string stopped = testing::run_segments(
        world, plan.segments, {period_s, [&](const planners::Segment& seg, double t) { report(world, seg.label, t); }});
    if (!stopped.empty()) std::printf("  stopped at %s\n", stopped.c_str());
    // As the executive does: up off the box, then home, out of the cameras' view.
    const std::string home = testing::return_home(world, robot, scene);
    box = world.box_truth();
    std::printf("  after: box at %.3f %.3f %.3f, tilt %.0f deg%s\n", box.position[0], box.position[1], box.position[2],
                tilt_deg(box), home.empty() ? "" : (", home failed: " + home).c_str());
  }
  return 0;
}
