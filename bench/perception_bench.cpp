// Perception, planar grasp detection, 6-DoF grasp sampling and pose reasoning on
// the sim's default clouds over seeded episodes: latency (median, p95) and the
// share of episodes the planar baseline certifies ungraspable at the start.
//   exg_bench_perception [EPISODES=200]
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "components/grasping/planar.hpp"
#include "components/pose_reasoner/pose_reasoner.hpp"
#include "components/perception/perception.hpp"
#include "components/sim/cloud.hpp"
#include "components/sim/world.hpp"

using namespace exg;
using Clock = std::chrono::steady_clock;

static double pct(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * (v.size() - 1))];
}

int main(int argc, char** argv) {
  const int episodes = argc > 1 ? std::atoi(argv[1]) : 200;
  sim::World world(EXG_SOURCE_DIR "/models/scene.xml", {});
  sim::DepthCameras cams(world.model(), 640, 480);
  planners::RobotModel robot(EXG_SOURCE_DIR "/models/panda.xml");
  planners::CollisionWorld world_model(EXG_SOURCE_DIR "/models/scene.xml");
  grasping::HandModel hand(robot);
  std::vector<double> t_perceive, t_planar, t_6dof, t_reason, points;
  int certified = 0, failed = 0, goals = 0;
  for (int s = 0; s < episodes; ++s) {
    world.reset(sim::sample_episode(static_cast<uint64_t>(s)));
    const auto cloud = sim::fuse_cloud(cams.render(world.data()), {});
    points.push_back(static_cast<double>(cloud.size()));
    try {
      auto t0 = Clock::now();
      const auto obj = perception::estimate_object(cloud.xyz);
      auto t1 = Clock::now();
      const auto grasps = grasping::detect_planar_grasps(obj.visible, obj.visible_normals, obj.floor_z);
      auto t2 = Clock::now();
      world_model.set_object({obj.box_pose, obj.box_size});
      const auto six = grasping::sample_antipodal_grasps(obj.completed, obj.completed_normals, hand, world_model);
      auto t3 = Clock::now();
      const auto goal = pose_reasoner::reason_goal(obj.box_pose, obj.box_size, robot, world_model, hand);
      auto t4 = Clock::now();
      t_perceive.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      t_planar.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
      t_6dof.push_back(std::chrono::duration<double, std::milli>(t3 - t2).count());
      t_reason.push_back(std::chrono::duration<double, std::milli>(t4 - t3).count());
      certified += grasps.empty();
      goals += goal.found;
    } catch (const std::exception& e) {
      ++failed;
      std::fprintf(stderr, "episode %d: %s\n", s, e.what());
    }
  }
  std::printf("%d episodes, fused cloud median %.0f points (5 mm voxels, 3 cameras at 640x480)\n\n", episodes,
              pct(points, 0.5));
  std::printf("%-28s %10s %10s\n", "stage", "median ms", "p95 ms");
  std::printf("%-28s %10.1f %10.1f\n", "perception", pct(t_perceive, 0.5), pct(t_perceive, 0.95));
  std::printf("%-28s %10.1f %10.1f\n", "planar grasp detection", pct(t_planar, 0.5), pct(t_planar, 0.95));
  std::printf("%-28s %10.1f %10.1f\n", "6-DoF antipodal sampling", pct(t_6dof, 0.5), pct(t_6dof, 0.95));
  std::printf("%-28s %10.1f %10.1f\n", "pose reasoning", pct(t_reason, 0.5), pct(t_reason, 0.95));
  std::printf("\ncertified ungraspable by the planar baseline: %d of %d (%.1f%%); perception failed on %d\n", certified,
              episodes, 100.0 * certified / episodes, failed);
  std::printf("pose reasoning found a graspable goal pose in %d of %d\n", goals, episodes);
  return 0;
}
