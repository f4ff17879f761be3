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
  // Two clouds, waited for rather than counted in a fixed window: a sensed capture
  // under the sanitizers on a loaded machine takes over a second.
  const auto clouds = exg::testing::run_exg("topic echo exg/sim/points --count 2 --duration 60");
  EXPECT_EQ(clouds.first, 0) << clouds.second.substr(0, 2000);
  EXPECT_NE(clouds.second.find("camera_origins:"), std::string::npos) << clouds.second.substr(0, 2000);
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
