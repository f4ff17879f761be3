// The model-predictive reposer on real renders of sampled episodes: its internal
// model moves a box the way a push should, its chosen action lowers goal flow in
// that model, and a decision keeps to its time budget.
#include "components/reposer_mpc/mpc.hpp"
#include "components/reposer_mpc/reachability.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "components/grasping/antipodal.hpp"
#include "components/perception/perception.hpp"
#include "components/pose_reasoner/pose_reasoner.hpp"
#include "components/sim/cameras.hpp"
#include "components/sim/cloud.hpp"
#include "components/sim/world.hpp"

namespace exg::reposer_mpc {
namespace {

const std::string kScene = EXG_SOURCE_DIR "/models/scene.xml";

struct Fixture {
  grasping::GraspModels models;
  std::vector<StaticGeom> statics = load_statics(kScene);
  std::vector<planners::PlacedShape> hand = models.hand.at(Eigen::Isometry3d::Identity(), 0.0);
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

// The object of episode `seed` as perception sees it, and the pose reasoner's goal.
struct Seen {
  ObjectView view;
  Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();
};

Seen observe(uint64_t seed) {
  sim::World world(kScene, {});
  sim::DepthCameras cams(world.model(), 640, 480);
  world.reset(sim::sample_episode(seed));
  const auto obj = perception::estimate_object(sim::fuse_cloud(cams.render(world.data()), {}).xyz);
  Seen s;
  s.view.pose = obj.box_pose;
  s.view.size = obj.box_size;
  s.view.surface = obj.completed;
  s.view.surface_normals = obj.completed_normals;
  auto& f = fixture();
  const auto d = pose_reasoner::reason_goal(obj.box_pose, obj.box_size, f.models.robot, f.models.world, f.models.hand);
  EXPECT_TRUE(d.found);
  s.goal = d.goal.pose;
  return s;
}

TEST(InternalModel, APushSlidesTheBoxAlong) {
  auto& f = fixture();
  const Eigen::Vector3d size(0.16, 0.12, 0.05);
  InternalModel model(f.statics, f.hand, size, {});
  InternalModel::Data d(model);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.45, 0.0, 0.01 + 0.025);
  d.start(pose, 0.2);
  const Eigen::Vector3d before = d.box_pose().translation();
  EXPECT_NEAR(before.z(), 0.035, 0.002) << "the box rests on the bin floor";
  // Push the -x face at mid height 10 cm along +x.
  PushAction a;
  a.contact = Eigen::Vector3d(0.45 - 0.08, 0.0, 0.035);
  a.normal = -Eigen::Vector3d::UnitX();
  a.motion = Eigen::Vector3d(0.10, 0, 0);
  d.push(a, {});
  const Eigen::Vector3d after = d.box_pose().translation();
  EXPECT_GT(after.x() - before.x(), 0.06) << "pushed along";
  EXPECT_LT(after.x() - before.x(), 0.11);
  EXPECT_NEAR(after.y(), before.y(), 0.02);
  EXPECT_NEAR(after.z(), before.z(), 0.003) << "still flat";
}

TEST(Mpc, TheChosenActionLowersGoalFlowInTheModel) {
  auto& f = fixture();
  const Seen s = observe(3);
  InternalModel model(f.statics, f.hand, s.view.size, {});
  MpcParams p;
  p.time_budget_s = 2.0;
  const Decision d = decide(model, s.view, s.goal, nullptr, p);
  std::printf("goal flow %.3f -> %.3f m predicted, %d rollouts in %d iterations, %.2f s\n", d.goal_flow_now,
              d.predicted_goal_flow, d.rollouts, d.iterations, d.seconds);
  ASSERT_TRUE(d.found) << d.why_not;
  EXPECT_LT(d.predicted_goal_flow, d.goal_flow_now - 0.005);
  // Replaying the action in a fresh model predicts the same.
  InternalModel::Data replay(model);
  replay.start(s.view.pose, 0.2);
  replay.push(d.action, p.rollout);
  EXPECT_NEAR(reposing::goal_flow(reposing::object_points(s.view.surface, s.view.pose), replay.box_pose(), s.goal),
              d.predicted_goal_flow, 0.01);
}

TEST(Mpc, KeepsToItsTimeBudget) {
  auto& f = fixture();
  const Seen s = observe(5);
  InternalModel model(f.statics, f.hand, s.view.size, {});
  planners::CollisionWorld world(kScene);
  world.set_object({s.view.pose, s.view.size});
  for (double budget : {0.3, 1.0}) {
    MpcParams p;
    p.time_budget_s = budget;
    const auto t0 = std::chrono::steady_clock::now();
    const Decision d = decide(model, s.view, s.goal,
                              push_plan_check(f.models.robot, world, planners::RobotModel::kHome, {}), p);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("budget %.1f s: %.2f s, %d rollouts, %d unreachable, found %d %s\n", budget, wall, d.rollouts,
                d.reach_rejected, d.found, d.why_not.c_str());
    // One rollout or plan may run past the deadline; not much more.
    EXPECT_LT(wall, budget + 0.25);
    EXPECT_GT(d.rollouts, 0);
  }
}

}  // namespace
}  // namespace exg::reposer_mpc
