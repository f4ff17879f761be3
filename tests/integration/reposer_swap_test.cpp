// Reposers swap while the system runs: the lifecycle manager deactivates one and
// activates the other, and the executive's next re-posing step is proposed by the
// new one through the same exg/reposer/propose service.
#include <gtest/gtest.h>

#include <csignal>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>

#include "exg/msg/types.hpp"
#include "runtime/dds/service.hpp"
#include "tests/integration/exg_cli.hpp"

extern char** environ;

namespace {

using namespace std::chrono_literals;
using namespace exg::msg;

template <class Pred>
bool eventually(Pred p, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!p()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(200ms);
  }
  return true;
}

std::string state_of(const std::string& component) {
  return exg::testing::run_exg("lifecycle get " + component + " --timeout 1").second;
}

class ReposerSwap : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string exe = std::string(EXG_BIN_DIR) + "/exg";
    const std::string file = std::string(EXG_SOURCE_DIR) + "/tests/integration/reposer_swap.yaml";
    std::vector<std::string> args{exe, "launch", file};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ASSERT_EQ(posix_spawn(&launcher_, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  }
  void TearDown() override {
    if (launcher_ > 0) {
      kill(launcher_, SIGINT);
      int status = 0;
      waitpid(launcher_, &status, 0);
    }
  }
  pid_t launcher_ = -1;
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
