// bringup/sim.yaml in its own processes: clouds arrive on exg/sim/points, every
// component comes up, and nothing subscribes to the ground truth (DESIGN's rule).
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <spawn.h>
#include <sys/wait.h>

#include "tests/integration/exg_cli.hpp"

extern char** environ;

namespace {

std::string exg(const std::string& args) { return exg::testing::run_exg(args).second; }

TEST(SimLaunch, PublishesClouds) {
  const std::string exe = std::string(EXG_BIN_DIR) + "/exg";
  const std::string file = std::string(EXG_SOURCE_DIR) + "/bringup/sim.yaml";
  std::vector<std::string> args{exe, "launch", file, "publish_rate_hz:=4"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t launcher;
  ASSERT_EQ(posix_spawn(&launcher, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  std::string state;
  for (int i = 0; i < 60 && state != "active\n"; ++i) state = exg("lifecycle get sim --timeout 1");
  ASSERT_EQ(state, "active\n");
  const auto hz = exg("topic hz exg/sim/points --duration 3");
  EXPECT_NE(hz.find("average rate: "), std::string::npos) << hz;
  const auto info = exg("topic info exg/sim/ground_truth");
  EXPECT_NE(info.find("transient_local"), std::string::npos) << info;
  // No decision-making component reads the truth: the topic has no subscriber at all.
  EXPECT_NE(info.find("subscribers: 0\n"), std::string::npos) << info;
  // The components of the running system all came up.
  for (const char* c : {"perception", "grasping", "pose_reasoner", "motion"}) {
    std::string st;
    for (int i = 0; i < 60 && st != "active\n"; ++i) st = exg(std::string("lifecycle get ") + c + " --timeout 1");
    EXPECT_EQ(st, "active\n") << c;
  }
  kill(launcher, SIGINT);
  int status = 0;
  waitpid(launcher, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

}  // namespace
