// The training environment: benchmark boxes with the pose reasoner's goal, pushes in
// the reposer's physics model, HACMan's reward and episode ends.
#include "components/reposer_learned/train_env.hpp"

#include "components/reposer_mpc/reachability.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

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

// reposer_mpc's decision as an action of this environment: at an object point, the
// motion in range, and (the decision searched this very model) no worse than the goal
// flow it started from, over a few episodes' first steps.
TEST(TrainEnv, DemonstrationsAreActionsThatDoNotLoseGoalFlow) {
  TrainEnv env;
  int demonstrated = 0;
  double before = 0, after = 0;
  for (uint64_t seed = 1000000; seed < 1000004; ++seed) {
    if (!env.reset(seed)) continue;
    reposer_mpc::MpcParams mpc;
    mpc.threads = 1;
    mpc.max_rollouts = 48;  // the same decision however fast the machine
    const auto a = env.demonstration(mpc);
    if (!a) continue;
    ++demonstrated;
    EXPECT_GE(a->first, 0);
    EXPECT_LT(a->first, env.observation().object_points);
    for (const float v : a->second) EXPECT_LE(std::abs(v), 1.0f);
    before += env.observation().goal_flow;
    after += env.step(a->first, a->second).goal_flow;
  }
  ASSERT_GE(demonstrated, 3);
  std::printf("mean goal flow %.3f -> %.3f m over %d demonstrated steps\n", before / demonstrated,
              after / demonstrated, demonstrated);
  EXPECT_LE(after, before + 0.005 * demonstrated);
}

// The pushes a demonstration's search tried are this environment's own steps: taken
// from the same state, each ends about where the search saw it end.
TEST(TrainEnv, TheSearchsTrialsAreStepsOfTheEnvironment) {
  TrainEnv env;
  uint64_t seed = 1000000;
  while (!env.reset(seed)) ++seed;
  reposer_mpc::MpcParams mpc;
  mpc.threads = 1;
  mpc.max_rollouts = 32;
  mpc.time_budget_s = 60;  // the rollouts, not a loaded machine's clock, end the search
  std::vector<TriedStep> tried;
  env.demonstration(mpc, &tried);
  ASSERT_GE(tried.size(), 8u);
  std::vector<double> differences;
  for (std::size_t k = 0; k < 8; ++k) {
    const TriedStep& t = tried[k];
    EXPECT_GE(t.point, 0);
    EXPECT_LT(t.point, env.observation().object_points);
    for (const float v : t.motion) EXPECT_LE(std::abs(v), 1.0f);
    EXPECT_EQ(t.next.size(), env.observation().features.size());
    EXPECT_NEAR(t.result.reward, -t.result.goal_flow - (t.result.outcome == "off_floor" ? 1.0 : 0.0), 1e-9);
    ASSERT_TRUE(env.reset(seed));
    differences.push_back(std::abs(env.step(t.point, t.motion).goal_flow - t.result.goal_flow));
  }
  std::sort(differences.begin(), differences.end());
  std::printf("goal flow after a tried push, search against environment: median difference %.4f m\n", differences[4]);
  EXPECT_LT(differences[4], 0.01);
}

// As the executive grasps as soon as a grasp fits, a push that leaves the box where one
// fits ends the episode as a success; with end_when_graspable off, only the goal flow
// counts. The pushes come from the search, which finds such ends (its bonus).
TEST(TrainEnv, AnEpisodeEndsAsASuccessWhereAGraspFits) {
  TrainEnv env;
  EnvParams flow_only;
  flow_only.end_when_graspable = false;
  TrainEnv other(flow_only);
  int graspable = 0;
  for (uint64_t seed = 1000000; seed < 1000012 && graspable < 1; ++seed) {
    if (!env.reset(seed)) continue;
    reposer_mpc::MpcParams mpc;
    mpc.threads = 1;
    mpc.max_rollouts = 64;
    mpc.time_budget_s = 60;
    std::vector<TriedStep> tried;
    env.demonstration(mpc, &tried);
    for (const TriedStep& t : tried) {
      if (!t.result.graspable) continue;
      ++graspable;
      EXPECT_TRUE(t.result.success);
      EXPECT_TRUE(t.result.done);
      // The same push as a step: judged by the grasp check where the box came to rest.
      ASSERT_TRUE(env.reset(seed));
      const StepResult r = env.step(t.point, t.motion);
      if (r.graspable) {
        EXPECT_TRUE(r.success && r.done);
      }
      grasping::GraspModels models;
      planners::CollisionWorld world(env.params().scene);
      const Eigen::Vector3d size(env.episode().size[0], env.episode().size[1], env.episode().size[2]);
      EXPECT_EQ(r.graspable, r.outcome == "pushed" && reposer_mpc::grasp_check(models.hand, world, size)(env.pose()));
      ASSERT_TRUE(other.reset(seed));
      const StepResult f = other.step(t.point, t.motion);
      EXPECT_FALSE(f.graspable);
      EXPECT_EQ(f.success, f.outcome != "off_floor" && f.goal_flow < flow_only.success_flow_m);
      break;
    }
  }
  EXPECT_GE(graspable, 1) << "the search found pushes that leave the box graspable";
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
