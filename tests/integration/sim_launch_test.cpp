// bringup/sim.yaml in its own processes: clouds arrive on exg/sim/points, every
// component comes up, and nothing subscribes to the ground truth (DESIGN's rule).
#include <gtest/gtest.h>

#include "tests/integration/exg_cli.hpp"

namespace {

std::string exg(const std::string& args) { return exg::testing::run_exg(args).second; }

TEST(SimLaunch, PublishesClouds) {
  exg::testing::Launch launch(std::string(EXG_SOURCE_DIR) + "/bringup/sim.yaml", {"publish_rate_hz:=4"});
  ASSERT_TRUE(launch.started());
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
  const int status = launch.stop();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

}  // namespace
