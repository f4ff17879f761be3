#include "components/lifecycle_manager/liveliness.hpp"

#include <gtest/gtest.h>

namespace exg::lifecycle_manager {
namespace {

using namespace std::chrono_literals;
using component::State;

TEST(Liveliness, LossReturnAndRespawn) {
  LivelinessTracker t(1s);
  t.watch("a");
  const auto t0 = Clock::now();
  EXPECT_TRUE(t.on_heartbeat("a", 1, State::ACTIVE, t0).empty());
  EXPECT_TRUE(t.on_heartbeat("stranger", 1, State::ACTIVE, t0).empty());
  EXPECT_FALSE(t.watched("stranger"));
  EXPECT_TRUE(t.check(t0 + 500ms).empty());
  auto lost = t.check(t0 + 1500ms);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].event, LivelinessEvent::lost);
  EXPECT_EQ(lost[0].state, State::ACTIVE);
  EXPECT_TRUE(t.check(t0 + 2000ms).empty()) << "reported once";
  EXPECT_FALSE(t.alive("a"));

  auto back = t.on_heartbeat("a", 2, State::UNCONFIGURED, t0 + 3s);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].event, LivelinessEvent::respawned);
  EXPECT_EQ(back[0].state, State::UNCONFIGURED);
  EXPECT_TRUE(t.alive("a"));

  t.check(t0 + 5s);
  auto returned = t.on_heartbeat("a", 2, State::ACTIVE, t0 + 6s);
  ASSERT_EQ(returned.size(), 1u);
  EXPECT_EQ(returned[0].event, LivelinessEvent::returned) << "same process, it had stalled";
}

TEST(Liveliness, FastRespawnWithoutNoticedLoss) {
  LivelinessTracker t(1s);
  t.watch("a");
  const auto t0 = Clock::now();
  t.on_heartbeat("a", 1, State::ACTIVE, t0);
  auto r = t.on_heartbeat("a", 9, State::UNCONFIGURED, t0 + 100ms);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].event, LivelinessEvent::respawned);
}

}  // namespace
}  // namespace exg::lifecycle_manager
