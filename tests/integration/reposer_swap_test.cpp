// Reposers swap while the system runs: the lifecycle manager deactivates one and
// activates the other, and the executive's next re-posing step is proposed by the
// new one through the same exg/reposer/propose service.
#include <gtest/gtest.h>

#include "exg/msg/types.hpp"
#include "runtime/dds/service.hpp"
#include "tests/integration/exg_cli.hpp"

namespace {

using namespace std::chrono_literals;
using namespace exg::msg;

using exg::testing::eventually;

std::string state_of(const std::string& component) {
  return exg::testing::run_exg("lifecycle get " + component + " --timeout 1").second;
}

class ReposerSwap : public ::testing::Test {
 protected:
  exg::testing::Launch launch_{std::string(EXG_SOURCE_DIR) + "/tests/integration/reposer_swap.yaml"};
  void SetUp() override { ASSERT_TRUE(launch_.started()); }
};

TEST_F(ReposerSwap, TheSwappedInReposerProposesTheNextStep) {
  ASSERT_TRUE(eventually([] { return state_of("reposer_mpc") == "active\n"; }, 60s)) << state_of("reposer_mpc");
  ASSERT_EQ(state_of("reposer_mpc_alt"), "inactive\n");

  exg::dds::Participant pp("reposer_swap_test");
  exg::dds::Client<RunEpisodeRequest, RunEpisodeReply> run(pp, "exg/executive/run_episode");
  auto first_step_by = [&](uint64_t seed) {
    const auto rep = run.call(RunEpisodeRequest{{}, seed, "mpc", 1}, 120s);
    EXPECT_TRUE(rep.status.ok) << rep.status.message;
    EXPECT_EQ(rep.result.reposer, "mpc") << rep.result.failure_reason << ": " << rep.result.failure_detail;
    return rep.result.steps.empty() ? std::string("(no step: ") + rep.result.failure_reason + ")"
                                    : rep.result.steps.front().component;
  };
  EXPECT_EQ(first_step_by(0), "reposer_mpc");
  // Asking for a kind that is not the active one ends the episode and says which is.
  const auto wrong = run.call(RunEpisodeRequest{{}, 0, "learned", 1}, 120s);
  EXPECT_EQ(wrong.result.failure_reason, "wrong_reposer") << wrong.result.failure_detail;
  EXPECT_NE(wrong.result.failure_detail.find("'mpc' (reposer_mpc)"), std::string::npos) << wrong.result.failure_detail;
  // The whole system ran an episode and no decision-maker reads the truth (DESIGN's rule).
  const auto truth = exg::testing::run_exg("topic info exg/sim/ground_truth").second;
  EXPECT_NE(truth.find("subscribers: 0\n"), std::string::npos) << truth;

  const auto swap = exg::testing::run_exg("lifecycle swap reposer_mpc reposer_mpc_alt");
  ASSERT_EQ(swap.first, 0) << swap.second;
  EXPECT_EQ(state_of("reposer_mpc"), "inactive\n");
  EXPECT_EQ(state_of("reposer_mpc_alt"), "active\n");
  EXPECT_EQ(first_step_by(0), "reposer_mpc_alt");

  // And back.
  ASSERT_EQ(exg::testing::run_exg("lifecycle swap reposer_mpc_alt reposer_mpc").first, 0);
  EXPECT_EQ(first_step_by(1), "reposer_mpc");
}

}  // namespace
