// reposer_mpc, reposer_learned and reposer_guided swap while the system runs: a policy
// trained for a few steps by `exg train` (its quality is not the point here) is loaded
// by reposer_learned and by reposer_guided (its critic), and the executive's re-posing
// steps are proposed by whichever reposer is active, through the same
// exg/reposer/propose service, each in turn and back to reposer_mpc.
#include <filesystem>

#include <gtest/gtest.h>

#include "exg/msg/types.hpp"
#include "runtime/dds/service.hpp"
#include "tests/integration/exg_cli.hpp"

namespace {

using namespace std::chrono_literals;
using namespace exg::msg;

using exg::testing::eventually;

const std::string kTrainDir =
    (std::filesystem::temp_directory_path() / ("learned_swap_test_" + std::to_string(::getpid()))).string();

std::string state_of(const std::string& component) {
  return exg::testing::run_exg("lifecycle get " + component + " --timeout 1").second;
}

// A policy from a short real training run.
std::string trained_checkpoint() {
  std::filesystem::remove_all(kTrainDir);
  const auto train = exg::testing::run_exg("train --out " + kTrainDir +
                                           " --steps 12 --random-steps 12 --envs 1 --batch 4 --checkpoint-every 12");
  EXPECT_EQ(train.first, 0) << train.second;
  return kTrainDir + "/checkpoint.pt";
}

class LearnedSwap : public ::testing::Test {
 protected:
  static void TearDownTestSuite() { std::filesystem::remove_all(kTrainDir); }
  exg::testing::Launch launch_{std::string(EXG_SOURCE_DIR) + "/tests/integration/learned_swap.yaml",
                               {"checkpoint:=" + trained_checkpoint()}};
  void SetUp() override { ASSERT_TRUE(launch_.started()); }
};

TEST_F(LearnedSwap, AllThreeReposersKeepAnsweringAcrossSwaps) {
  ASSERT_TRUE(eventually([] { return state_of("reposer_mpc") == "active\n"; }, 60s)) << state_of("reposer_mpc");
  ASSERT_TRUE(eventually([] { return state_of("reposer_learned") == "inactive\n"; }, 60s))
      << state_of("reposer_learned");
  ASSERT_TRUE(eventually([] { return state_of("reposer_guided") == "inactive\n"; }, 60s))
      << state_of("reposer_guided");

  exg::dds::Participant pp("learned_swap_test");
  exg::dds::Client<RunEpisodeRequest, RunEpisodeReply> run(pp, "exg/executive/run_episode");
  // The reposer that proposed the first step of episode `seed` with `kind` asked for.
  auto first_step_by = [&](uint64_t seed, const std::string& kind) {
    const auto rep = run.call(RunEpisodeRequest{{}, seed, kind, 2}, 180s);
    EXPECT_TRUE(rep.status.ok) << rep.status.message;
    EXPECT_EQ(rep.result.reposer, kind) << rep.result.failure_reason << ": " << rep.result.failure_detail;
    return rep.result.steps.empty() ? std::string("(no step: ") + rep.result.failure_reason + ")"
                                    : rep.result.steps.front().component;
  };
  EXPECT_EQ(first_step_by(0, "mpc"), "reposer_mpc");

  const auto swap = exg::testing::run_exg("lifecycle swap reposer_mpc reposer_learned");
  ASSERT_EQ(swap.first, 0) << swap.second;
  EXPECT_EQ(state_of("reposer_mpc"), "inactive\n");
  EXPECT_EQ(state_of("reposer_learned"), "active\n");
  EXPECT_EQ(first_step_by(0, "learned"), "reposer_learned");
  EXPECT_EQ(first_step_by(1, "learned"), "reposer_learned");

  ASSERT_EQ(exg::testing::run_exg("lifecycle swap reposer_learned reposer_guided").first, 0);
  EXPECT_EQ(state_of("reposer_learned"), "inactive\n");
  EXPECT_EQ(state_of("reposer_guided"), "active\n");
  EXPECT_EQ(first_step_by(0, "guided"), "reposer_guided");

  ASSERT_EQ(exg::testing::run_exg("lifecycle swap reposer_guided reposer_mpc").first, 0);
  EXPECT_EQ(first_step_by(1, "mpc"), "reposer_mpc");
}

}  // namespace
