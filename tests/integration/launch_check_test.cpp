// `exg launch --check` on every launch file bringup/ ships: each resolves against the
// plugins on disk (every component constructed, every parameter checked). Apart from
// launch_test so that the runtime's tests (and their TSan build) load no plugin but
// the demo's.
#include <gtest/gtest.h>

#include "runtime/launch/check.hpp"

namespace exg::launch {
namespace {

TEST(LaunchCheck, PassesTheShippedLaunchFiles) {
  for (const char* f : {"talker_demo.yaml", "sim.yaml", "demo.yaml", "learned.yaml", "guided.yaml", "eval.yaml"}) {
    const auto problems = check_launch(parse_launch_file(std::string(EXG_SOURCE_DIR) + "/bringup/" + f));
    EXPECT_TRUE(problems.empty()) << f << ": " << ::testing::PrintToString(problems);
  }
}

}  // namespace
}  // namespace exg::launch
