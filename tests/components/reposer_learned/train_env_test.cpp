// The training environment: benchmark boxes with the pose reasoner's goal, pushes in
// the reposer's physics model, HACMan's reward and episode ends.
#include "components/reposer_learned/train_env.hpp"

#include <gtest/gtest.h>

namespace exg::reposer_learned {
namespace {

TEST(TrainEnv, EpisodesStartFlatWithAGoalAndTheirFlow) {
  TrainEnv env;
  int with_goal = 0;
  for (uint64_t seed = 1000000; seed < 1000006; ++seed) {
    if (!env.reset(seed)) continue;
    ++with_goal;
    const auto& obs = env.observation();
    EXPECT_EQ(obs.object_points, env.params().observation.object_points);
    EXPECT_EQ(obs.points(), obs.object_points + env.params().observation.background_points);
    EXPECT_NEAR(env.pose().translation().z(), 0.01 + env.episode().size[2] / 2, 0.003) << "lying flat";
    EXPECT_GT(obs.goal_flow, env.params().success_flow_m) << "the goal is another face: the box must turn";
    EXPECT_EQ(env.steps(), 0);
  }
  EXPECT_GE(with_goal, 4);
}

TEST(TrainEnv, APushMovesTheBoxAndTheRewardIsMinusItsGoalFlow) {
  TrainEnv env;
  uint64_t seed = 1000000;
  while (!env.reset(seed)) ++seed;
  // The object point nearest the box's centre in x y at mid height on its -x side,
  // pushed along +x through the box.
  const auto& obs = env.observation();
  const Eigen::Vector3d c = env.pose().translation();
  int best = 0;
  double best_score = -1e9;
  for (int i = 0; i < obs.object_points; ++i) {
    const Eigen::Vector3d n = obs.normals[static_cast<std::size_t>(i)];
    const Eigen::Vector3d towards = (c - obs.contacts[static_cast<std::size_t>(i)]).normalized();
    const double score = n.dot(-towards) - std::abs(obs.contacts[static_cast<std::size_t>(i)].z() - c.z()) * 10;
    if (n.z() < 0.5 && score > best_score) {
      best_score = score;
      best = i;
    }
  }
  const Eigen::Vector3d dir = -obs.normals[static_cast<std::size_t>(best)];
  const std::array<float, 3> motion{float(0.5 * dir.x()), float(0.5 * dir.y()), 0.0f};
  const Eigen::Vector3d before = env.pose().translation();
  const StepResult r = env.step(best, motion);
  EXPECT_EQ(env.steps(), 1);
  if (r.outcome == "pushed") EXPECT_GT((env.pose().translation() - before).norm(), 0.02) << "it moved";
  else EXPECT_EQ(r.outcome, "blocked");
  EXPECT_NEAR(r.goal_flow, env.observation().goal_flow, 1e-12);
  EXPECT_NEAR(r.reward, -r.goal_flow - (r.outcome == "blocked" ? env.params().blocked_penalty : 0.0), 1e-12);
  // At most max_steps steps.
  StepResult last = r;
  while (!last.done) last = env.step(0, {0, 0, 0});
  EXPECT_LE(env.steps(), env.params().max_steps);
  EXPECT_TRUE(last.success || last.outcome == "off_floor" || env.steps() == env.params().max_steps);
}

TEST(TrainEnv, ActionsAreAtObjectPoints) {
  TrainEnv env;
  uint64_t seed = 1000000;
  while (!env.reset(seed)) ++seed;
  EXPECT_THROW(env.step(env.observation().object_points, {0, 0, 0}), std::out_of_range);
  EXPECT_THROW(env.step(-1, {0, 0, 0}), std::out_of_range);
}

}  // namespace
}  // namespace exg::reposer_learned
