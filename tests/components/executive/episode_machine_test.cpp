// The episode machine against a scripted system: the stages it goes through and
// every way an episode ends — grasped, a stage refused or timing out, a component
// lost, a grasp that slips, a push out of reach, out of steps.
#include <gtest/gtest.h>

#include "components/executive/episode_machine.hpp"
#include "tests/support/fake_episode_system.hpp"

namespace exg::executive {
namespace {

using exg::testing::FakeEpisodeSystem;
using Why = CallFailed::Why;

std::vector<std::string> stages_of(const msg::EpisodeResult& r) {
  std::vector<std::string> out;
  for (const auto& s : r.stages) out.push_back(s.stage);
  return out;
}

msg::EpisodeResult run(FakeEpisodeSystem& system, const std::string& reposer = "mpc", EpisodeOptions o = {}) {
  return EpisodeMachine(system, 7, reposer, o).run();
}

TEST(EpisodeMachine, TheBaselineGraspsAtOnce) {
  FakeEpisodeSystem system;
  system.grasps_per_look = {{FakeEpisodeSystem::grasp_at(0.5)}};
  const auto r = run(system, "none");
  EXPECT_TRUE(r.grasped);
  EXPECT_EQ(r.failure_reason, "");
  EXPECT_EQ(r.certification, msg::Certification::UNGRASPABLE);
  EXPECT_EQ(stages_of(r), (std::vector<std::string>{"reset", "capture", "perceive", "certify", "reason",
                                                     "detect_grasps", "plan_grasp", "execute_grasp", "hold"}));
  EXPECT_EQ(r.grasp_attempts, 1u);
  EXPECT_TRUE(r.steps.empty());
  EXPECT_EQ(r.sim_end.sec, static_cast<int32_t>(system.commands.size())) << "the last command's end";
}

TEST(EpisodeMachine, AReposedBoxIsGraspedAfterAPush) {
  FakeEpisodeSystem system;
  system.grasps_per_look = {{}, {FakeEpisodeSystem::grasp_at(0.5)}};
  const auto r = run(system);
  EXPECT_TRUE(r.grasped) << r.failure_reason << ": " << r.failure_detail;
  EXPECT_EQ(stages_of(r), (std::vector<std::string>{"reset", "capture", "perceive", "certify", "reason",
                                                     "detect_grasps", "propose", "plan_push", "execute_push",
                                                     "return", "capture", "perceive", "detect_grasps",
                                                     "plan_grasp", "execute_grasp", "hold"}));
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_EQ(r.steps[0].outcome, "executed");
  EXPECT_EQ(r.steps[0].component, "reposer_mpc");
  EXPECT_EQ(r.steps[0].grasp_candidates, 1u) << "the look after the push found one";
  EXPECT_GT(r.steps[0].goal_flow, 0) << "measured on the next observation";
  ASSERT_EQ(system.proposals.size(), 1u);
  EXPECT_EQ(system.proposals[0].step, 0);
  EXPECT_TRUE(r.goal_found);
  EXPECT_EQ(r.goal_face, "+x");
  EXPECT_GT(r.initial_goal_flow, 0);
  // The moments for the report's pictures: where the push ended, and the lift, each at
  // the sim time its command ended (the fake's clock counts commands).
  ASSERT_EQ(r.moments.size(), 2u);
  EXPECT_EQ(r.moments[0].label, "push, step 1");
  EXPECT_EQ(r.moments[1].label, "lift");
  EXPECT_LT(r.moments[0].sim_time.sec, r.moments[1].sim_time.sec);
  EXPECT_LE(r.moments[1].sim_time.sec, r.sim_end.sec);
}

TEST(EpisodeMachine, ABoxTheBaselineGraspsAtTheStartIsNotCertified) {
  FakeEpisodeSystem system;
  system.planar_grasps = true;
  const auto r = run(system);
  EXPECT_EQ(r.failure_reason, "not_certified");
  EXPECT_EQ(r.certification, msg::Certification::GRASPABLE);
  EXPECT_EQ(stages_of(r).back(), "certify");
}

TEST(EpisodeMachine, ReposingNeedsAGoalTheBaselineDoesNot) {
  FakeEpisodeSystem system;
  system.goal_found = false;
  const auto r = run(system);
  EXPECT_EQ(r.failure_reason, "no_goal");
  EXPECT_EQ(r.failure_detail, "no pose of this box is graspable");
  FakeEpisodeSystem baseline;
  baseline.goal_found = false;
  EXPECT_EQ(run(baseline, "none").failure_reason, "no_grasp");
}

// Each service refusing its request ends the episode with the stage's reason.
TEST(EpisodeMachine, ARefusedRequestNamesItsStage) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"reset", "reset_failed"},        {"capture", "capture_failed"},          {"perceive", "perception_failed"},
      {"certify", "certify_failed"},    {"detect_grasps", "grasp_detection_failed"},
      {"propose", "reposer_failed"},    {"execute", "execute_failed"}};
  for (const auto& [call, reason] : cases) {
    FakeEpisodeSystem system;
    system.refused[call] = "refused by the test";
    const auto r = run(system);
    EXPECT_EQ(r.failure_reason, reason) << call;
    EXPECT_EQ(r.failure_detail, "refused by the test") << call;
    EXPECT_FALSE(r.grasped);
  }
}

// A call that times out or finds no server ends the episode in the stage it was made in.
TEST(EpisodeMachine, ACallThatTimesOutNamesTheStageItWasMadeIn) {
  const std::vector<std::tuple<std::string, int, std::string>> cases{
      {"reset", 1, "reset"},     {"capture", 1, "capture"},     {"perceive", 1, "perceive"},
      {"certify", 1, "certify"}, {"reason", 1, "reason"},       {"execute", 1, "reason"},  // opens the gripper
      {"detect_grasps", 1, "detect_grasps"}, {"propose", 1, "propose"}, {"plan", 1, "plan_push"},
      {"execute", 2, "execute_push"},        {"plan", 2, "return"},      {"capture", 2, "capture"}};
  for (const auto& [call, nth, stage] : cases) {
    for (const Why why : {Why::timeout, Why::unavailable}) {
      FakeEpisodeSystem system;
      system.fault = FakeEpisodeSystem::Fault{call, nth, why};
      const auto r = run(system);
      const std::string suffix = why == Why::timeout ? "_timeout" : "_unavailable";
      EXPECT_EQ(r.failure_reason, stage + suffix) << call << " #" << nth;
      EXPECT_EQ(r.failure_detail, call + " failed");
      EXPECT_EQ(stages_of(r).back(), stage) << "the failing stage is timed too";
    }
  }
}

TEST(EpisodeMachine, ALostComponentEndsTheAttemptAndSaysWhere) {
  FakeEpisodeSystem system;
  system.fault = FakeEpisodeSystem::Fault{"propose", 1, Why::component_lost};
  const auto r = run(system);
  EXPECT_EQ(r.failure_reason, "component_lost");
  EXPECT_EQ(r.failure_detail, "lost during propose: perception (process restarted)");
  EXPECT_EQ(system.calls.back(), "propose") << "nothing more is asked of the system";
}

TEST(EpisodeMachine, AGraspThatSlipsIsNotTriedAgain) {
  FakeEpisodeSystem system;
  system.slips = 1;
  system.grasps_per_look = {{FakeEpisodeSystem::grasp_at(0.5), FakeEpisodeSystem::grasp_at(0.55)}};
  const auto r = run(system);
  EXPECT_TRUE(r.grasped) << r.failure_reason << ": " << r.failure_detail;
  EXPECT_EQ(r.drops, 1u);
  EXPECT_TRUE(r.steps.empty()) << "a slip is not a re-posing step";
  std::vector<double> grasped_at;
  for (const auto& p : system.plans)
    if (p.kind == msg::PrimitiveKind::PRIMITIVE_GRASP) grasped_at.push_back(p.grasp.tcp.position.x);
  EXPECT_EQ(grasped_at, (std::vector<double>{0.5, 0.55})) << "the second look skips the grasp that slipped";
  // Let go, then home and look again.
  const auto s = stages_of(r);
  EXPECT_EQ(std::vector<std::string>(s.begin() + 8, s.begin() + 12),
            (std::vector<std::string>{"hold", "return", "capture", "perceive"}));
}

TEST(EpisodeMachine, ASlipWithNoStepLeftIsADrop) {
  FakeEpisodeSystem system;
  system.slips = 1;
  system.grasps_per_look = {{FakeEpisodeSystem::grasp_at(0.5)}};
  const auto r = run(system, "none");
  EXPECT_EQ(r.failure_reason, "dropped");
  EXPECT_FALSE(r.grasped);
}

TEST(EpisodeMachine, APushOutOfReachMovesNothingAndTheNextStepTriesAgain) {
  FakeEpisodeSystem system;
  system.push_plans_refused = true;
  EpisodeOptions o;
  o.max_steps = 3;
  const auto r = run(system, "mpc", o);
  EXPECT_EQ(r.failure_reason, "no_grasp_after_reposing");
  EXPECT_EQ(r.failure_detail, "no graspable pose after 3 re-posing steps");
  ASSERT_EQ(r.steps.size(), 3u);
  for (const auto& step : r.steps) {
    EXPECT_EQ(step.outcome, "plan_failed");
    EXPECT_EQ(step.detail, "the contact is out of reach");
  }
  ASSERT_EQ(system.proposals.size(), 3u);
  EXPECT_EQ(system.proposals[2].step, 2);
  EXPECT_NE(system.proposals[0].rng_seed, system.proposals[1].rng_seed) << "each step samples afresh";
  EXPECT_EQ(std::count(system.calls.begin(), system.calls.end(), "capture"), 1) << "the box has not moved";
}

TEST(EpisodeMachine, ANoActionStepIsRecordedAndTheNextStepAsksAgain) {
  FakeEpisodeSystem system;
  system.action_found = false;
  EpisodeOptions o;
  o.max_steps = 2;
  const auto r = run(system, "mpc", o);
  EXPECT_EQ(r.failure_reason, "no_grasp_after_reposing");
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_EQ(r.steps[0].outcome, "no_action");
}

TEST(EpisodeMachine, AnotherReposerThanAskedForEndsTheEpisode) {
  FakeEpisodeSystem system;
  system.reposer = "learned";
  const auto r = run(system, "mpc");
  EXPECT_EQ(r.failure_reason, "wrong_reposer");
  EXPECT_NE(r.failure_detail.find("exg lifecycle swap reposer_learned"), std::string::npos) << r.failure_detail;
}

TEST(EpisodeMachine, GraspsThatCannotBePlannedEndTheBaselineWithThePlannersWord) {
  FakeEpisodeSystem system;
  system.grasps_per_look = {{FakeEpisodeSystem::grasp_at(0.5), FakeEpisodeSystem::grasp_at(0.55)}};
  system.grasp_plans_refused = 2;
  const auto r = run(system, "none");
  EXPECT_EQ(r.failure_reason, "plan_failed");
  EXPECT_EQ(r.failure_detail, "no collision-free approach");
  EXPECT_EQ(r.grasp_attempts, 2u);
  // With steps left the episode re-poses instead.
  FakeEpisodeSystem reposing;
  reposing.grasps_per_look = {{FakeEpisodeSystem::grasp_at(0.5)}};
  reposing.grasp_plans_refused = 1;
  EXPECT_TRUE(run(reposing).grasped);
  EXPECT_EQ(reposing.proposals.size(), 1u);
}

TEST(EpisodeMachine, AtMostMaxGraspAttemptsArePlanned) {
  FakeEpisodeSystem system;
  system.grasps_per_look = {std::vector<msg::GraspPose>(5, FakeEpisodeSystem::grasp_at(0.5))};
  system.grasp_plans_refused = 5;
  EpisodeOptions o;
  o.max_grasp_attempts = 3;
  const auto r = run(system, "none", o);
  EXPECT_EQ(r.failure_reason, "plan_failed");
  EXPECT_EQ(r.grasp_attempts, 3u);
}

TEST(EpisodeMachine, AHandStillTouchingSomethingLiftsBeforeGoingHome) {
  FakeEpisodeSystem system;
  system.home_starts_in_collision = true;
  system.grasps_per_look = {{}, {FakeEpisodeSystem::grasp_at(0.5)}};
  EpisodeOptions o;
  const auto r = run(system, "mpc", o);
  EXPECT_TRUE(r.grasped) << r.failure_reason << ": " << r.failure_detail;
  const auto lift = std::find_if(system.commands.begin(), system.commands.end(), [](const msg::ExecuteRequest& c) {
    return c.kind == msg::ExecuteKind::EXECUTE_PUSH;
  });
  ASSERT_NE(lift, system.commands.end());
  EXPECT_EQ(lift->push.distance, o.unstick_lift_m);
  EXPECT_EQ(lift->push.direction.z, 1);
}

TEST(EpisodeMachine, NoPathHomeEndsTheEpisode) {
  // The push is carried out; no path home is found after it.
  struct HomeRefused : FakeEpisodeSystem {
    msg::PlanReply plan(const msg::PlanRequest& r) override {
      auto reply = FakeEpisodeSystem::plan(r);
      if (r.kind == msg::PrimitiveKind::PRIMITIVE_JOINT_GOAL) reply.status = {false, "no path home"};
      return reply;
    }
  } system;
  const auto r = run(system);
  EXPECT_EQ(r.failure_reason, "return_failed");
  EXPECT_EQ(r.failure_detail, "no path home");
  EXPECT_TRUE(r.steps.empty()) << "the step is recorded once the box is seen again";
}

TEST(EpisodeMachine, TheGripperOpensToTheStrokeOfTheOptions) {
  FakeEpisodeSystem system;
  system.grasps_per_look = {{FakeEpisodeSystem::grasp_at(0.5, 0.07)}};
  EpisodeOptions o;
  EXPECT_TRUE(run(system, "none", o).grasped);
  EXPECT_EQ(system.commands.front().gripper.width, o.gripper.stroke_m) << "opened before the first look for grasps";
  EXPECT_EQ(system.plans.front().grasp.opening, o.gripper.stroke_m) << "0.07 + 0.02 is past the stroke";
}

}  // namespace
}  // namespace exg::executive
