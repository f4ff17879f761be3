// The replay keeps demonstrations for good and draws the share of them asked for; a
// file of transitions reads back exactly what was written.
#include "components/reposer_learned/replay.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

namespace exg::reposer_learned {
namespace {

constexpr int kPoints = 3;

Transition transition(float tag, bool demo) {
  Transition t;
  for (int i = 0; i < kPoints * kFeatures; ++i) {
    t.obs.push_back(tag + 0.001f * static_cast<float>(i));
    t.next.push_back(-tag - 0.001f * static_cast<float>(i));
  }
  t.point = static_cast<int64_t>(tag) % 2;
  t.action = {tag / 100, -tag / 100, 0.5f};
  t.reward = -tag / 10;
  t.done = demo ? 1.0f : 0.0f;
  t.demo = demo ? 1.0f : 0.0f;
  return t;
}

// Demonstrations are never overwritten; the ring keeps the last `capacity` others.
TEST(Replay, DemonstrationsStayWhileTheRingTurns) {
  Replay r(4);
  r.push(transition(1, true));
  for (int i = 0; i < 10; ++i) r.push(transition(10.0f + static_cast<float>(i), false));
  EXPECT_EQ(r.size(), 5u);
  EXPECT_EQ(r.demonstrations(), 1u);
  const auto all = r.all();
  EXPECT_EQ(all.front()->demo, 1.0f);
  for (std::size_t i = 1; i < all.size(); ++i) EXPECT_GE(all[i]->obs[0], 16.0f) << "an old one was kept";
}

TEST(Replay, BatchesDrawTheDemonstrationShareAskedFor) {
  for (const double share : {0.0, 0.5}) {
    Replay r(1000, share);
    r.push(transition(1, true));
    for (int i = 0; i < 99; ++i) r.push(transition(2, false));
    std::mt19937_64 rng(4);
    const Batch b = r.sample(4000, kPoints, 2, rng);
    double demos = 0;
    for (const float d : b.demo) demos += d;
    // As kept: 1 in 100; with a share: half.
    EXPECT_NEAR(demos / b.size, share > 0 ? 0.5 : 0.01, share > 0 ? 0.03 : 0.006) << "share " << share;
  }
}

TEST(Replay, AFileOfTransitionsReadsBackBitForBit) {
  const auto path = std::filesystem::temp_directory_path() / ("exg_replay_" + std::to_string(getpid()) + ".bin");
  const Transition a = transition(3, true), b = transition(4, false);
  TransitionFileHeader h;
  h.points = kPoints;
  h.object_points = 2;
  h.demonstrated_steps = 7;
  h.next_episode_seed = 1000042;
  h.seconds = 12.5;
  h.settings = R"({"motion_m":0.15})";
  save_transitions(path.string(), h, {&a, &b});
  TransitionFileHeader back;
  const auto loaded = load_transitions(path.string(), back);
  ASSERT_EQ(loaded.size(), 2u);
  EXPECT_EQ(back.transitions, 2);
  EXPECT_EQ(back.points, kPoints);
  EXPECT_EQ(back.object_points, 2);
  EXPECT_EQ(back.demonstrated_steps, 7);
  EXPECT_EQ(back.next_episode_seed, 1000042u);
  EXPECT_EQ(back.seconds, 12.5);
  EXPECT_EQ(back.settings, h.settings);
  for (int k = 0; k < 2; ++k) {
    const Transition& want = k == 0 ? a : b;
    const Transition& got = loaded[static_cast<std::size_t>(k)];
    EXPECT_EQ(got.obs, want.obs);
    EXPECT_EQ(got.next, want.next);
    EXPECT_EQ(got.point, want.point);
    EXPECT_EQ(got.action, want.action);
    EXPECT_EQ(got.reward, want.reward);
    EXPECT_EQ(got.done, want.done);
    EXPECT_EQ(got.demo, want.demo);
  }
  // Cut short, or not such a file at all: a clear error, not garbage.
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 8);
  EXPECT_THROW(load_transitions(path.string(), back), std::runtime_error);
  std::ofstream(path) << "hello\n";
  EXPECT_THROW(load_transitions(path.string(), back), std::runtime_error);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace exg::reposer_learned
