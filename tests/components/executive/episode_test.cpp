// A short end-to-end episode through every component, with the baseline reposer.
#include <gtest/gtest.h>

#include "runtime/container/container.hpp"

namespace {

using namespace std::chrono_literals;
using namespace exg::msg;

TEST(Episode, BaselineEpisodeIsCertifiedAndFindsNoGraspOnAFlatBox) {
  exg::container::Container c("episode_test_container");
  for (const auto& s : exg::container::parse_specs(YAML::Load(
           "[{type: sim::Sim, name: sim, state: active, params: {publish_rate_hz: 0}},"
           " {type: perception::Perception, name: perception, state: active, params: {estimate_on_topic: false}},"
           " {type: grasping::Grasping, name: grasping, state: active},"
           " {type: pose_reasoner::PoseReasoner, name: pose_reasoner, state: active},"
           " {type: motion::Motion, name: motion, state: active},"
           " {type: executive::Executive, name: executive, state: active, params: {propose_timeout_s: 2}}]")))
    c.load(s);
  exg::dds::Participant pp("episode_test");
  exg::dds::Client<RunEpisodeRequest, RunEpisodeReply> run(pp, "exg/executive/run_episode");
  auto rep = run.call(RunEpisodeRequest{{}, 5, "none", 0}, 120s);
  ASSERT_TRUE(rep.status.ok) << rep.status.message;
  const auto& r = rep.result;
  EXPECT_EQ(r.seed, 5u);
  EXPECT_EQ(r.certification, Certification::UNGRASPABLE);
  EXPECT_FALSE(r.grasped);
  EXPECT_EQ(r.failure_reason, "no_grasp") << r.failure_detail;
  EXPECT_TRUE(r.goal_found) << "the pose reasoner knows a graspable pose";
  std::vector<std::string> stages;
  for (const auto& s : r.stages) stages.push_back(s.stage);
  EXPECT_EQ(stages, (std::vector<std::string>{"reset", "capture", "perceive", "certify", "reason", "detect_grasps"}));

  // A reposer that is not running: the episode says so instead of hanging.
  rep = run.call(RunEpisodeRequest{{}, 5, "mpc", 0}, 120s);
  EXPECT_EQ(rep.result.failure_reason, "propose_unavailable") << rep.result.failure_detail;
  EXPECT_NE(rep.result.failure_detail.find("exg/reposer/propose"), std::string::npos) << rep.result.failure_detail;
}

}  // namespace
