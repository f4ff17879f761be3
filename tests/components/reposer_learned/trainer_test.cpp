// The trainer's schedule: reposer_mpc's demonstrations first, the learner's updates
// on them once they are done, then the policy; a run resumes where its checkpoint is
// and does not pretrain again.
#include "components/reposer_learned/trainer.hpp"

#include "components/reposer_learned/replay.hpp"

#include <filesystem>
#include <random>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

namespace exg::reposer_learned {
namespace {

TrainParams tiny() {
  TrainParams p;
  p.envs = 2;
  p.batch = 2;
  p.updates_per_step = 0.5;  // one update a round of two steps
  p.random_steps = 0;
  p.demo_steps = 4;
  p.demo_budget_s = 0.05;
  p.pretrain_updates = 3;
  p.checkpoint_every = 4;
  p.network = NetworkConfig{kFeatures, 16, 16};
  p.env.observation.object_points = 40;
  p.env.observation.background_points = 40;
  return p;
}

std::size_t lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

TEST(Trainer, DemonstrationsThenPretrainingThenThePolicyAndResume) {
  const auto dir = std::filesystem::temp_directory_path() / ("exg_trainer_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  TrainParams p = tiny();
  p.steps = 8;
  {
    Trainer t(p, dir.string(), false);
    t.run({});
    EXPECT_EQ(t.state().steps, 8);
    // A round of two steps each way (4 rounds), and the 3 on the demonstrations.
    EXPECT_EQ(t.state().updates, 4 + 3);
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "checkpoint.pt"));
  EXPECT_GE(lines(dir / "train.csv"), 1u);  // the header, and a line per finished episode
  EXPECT_THROW(Trainer(p, dir.string(), false), std::runtime_error) << "a fresh run would overwrite it";
  p.steps = 10;
  Trainer again(p, dir.string(), true);
  again.run({});
  EXPECT_EQ(again.state().steps, 10);
  EXPECT_EQ(again.state().updates, 7 + 1) << "no second pretraining after a resume";
  std::filesystem::remove_all(dir);
}

// A run can write its demonstrations to a file, and another start from that file in
// their place: at the demonstrated steps and seconds, pretrained, not demonstrating.
TEST(Trainer, AFileOfDemonstrationsStandsInForMakingThem) {
  const auto base = std::filesystem::temp_directory_path() / ("exg_trainer_demos_" + std::to_string(getpid()));
  std::filesystem::remove_all(base);
  TrainParams p = tiny();
  p.steps = 4;  // the demonstrations only
  p.learn_tried = true;
  p.demos_out = (base / "demos.bin").string();
  TrainParams small = p;
  small.replay = 10;
  EXPECT_THROW(Trainer(small, (base / "small").string(), false), std::invalid_argument)
      << "a replay that would drop some of the searches' trials before they are written";
  TrainState made;
  {
    Trainer t(p, (base / "made").string(), false);
    t.run({});
    made = t.state();
  }
  ASSERT_TRUE(std::filesystem::exists(p.demos_out));
  TransitionFileHeader h;
  const auto kept = load_transitions(p.demos_out, h);
  EXPECT_EQ(h.demonstrated_steps, 4);
  EXPECT_EQ(static_cast<int64_t>(kept.size()), 4 + made.tried);
  EXPECT_GT(made.tried, 0);

  TrainParams q = tiny();
  q.demo_steps = 0;
  q.demos_in = {p.demos_out};
  q.steps = 6;
  Trainer t(q, (base / "from_file").string(), false);
  EXPECT_EQ(t.state().steps, 4);
  EXPECT_EQ(t.state().tried, made.tried);
  EXPECT_EQ(t.state().next_episode_seed, made.next_episode_seed);
  t.run({});
  EXPECT_EQ(t.state().steps, 6);
  EXPECT_EQ(t.state().updates, 3 + 1) << "the pretraining on the file, then one round of the policy";
  EXPECT_GT(t.state().seconds, h.seconds);

  TrainParams twice = q;
  twice.demos_in = {p.demos_out, p.demos_out};
  Trainer both(twice, (base / "two_files").string(), false);
  EXPECT_EQ(both.state().steps, 2 * 4) << "two files' steps add up";
  EXPECT_EQ(both.state().tried, 2 * made.tried);
  EXPECT_DOUBLE_EQ(both.state().seconds, 2 * h.seconds);

  TrainParams other = q;
  other.env.observation.object_points = 30;
  EXPECT_THROW(Trainer(other, (base / "other").string(), false), std::runtime_error)
      << "transitions observed with other settings";
  std::filesystem::remove_all(base);
}

// With imitate_successes, what teaches as a demonstration is a transition that ended
// in success; leaving the floor also ends one, but is no success.
TEST(Trainer, SuccessesAreTheTransitionsThatEndWell) {
  EnvParams env;
  Transition t;
  t.done = 1;
  t.reward = -0.02f;  // the goal reached
  EXPECT_TRUE(ended_in_success(t, env));
  t.reward = -0.3f;   // a grasp fits, far from the goal pose
  EXPECT_TRUE(ended_in_success(t, env));
  t.reward = static_cast<float>(-0.05 - env.off_floor_penalty);  // off the floor
  EXPECT_FALSE(ended_in_success(t, env));
  t.done = 0;
  t.reward = -0.02f;  // out of steps, or on its way
  EXPECT_FALSE(ended_in_success(t, env));
}

// The policy's point is one whose push the hand can start, as at runtime; the check is
// asked at most clear_checks times.
TEST(Trainer, ThePolicyChoosesAmongClearPoints) {
  Td3 td3(NetworkConfig{kFeatures, 16, 16}, Td3Params{}, 1);
  Observation obs;
  obs.object_points = 20;
  std::mt19937_64 rng(3);
  std::normal_distribution<float> n(0, 1);
  for (int i = 0; i < 40 * kFeatures; ++i) obs.features.push_back(n(rng));
  TrainParams p;
  p.clear_checks = 50;
  int asked = 0;
  const Trainer::ClearCheck only_7 = [&](int point, const std::array<float, 3>&) { return ++asked, point == 7; };
  EXPECT_EQ(Trainer::choose(td3, obs, false, p, rng, only_7).first, 7);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(Trainer::choose(td3, obs, true, p, rng, only_7).first, 7);
  p.clear_checks = 5;
  asked = 0;
  Trainer::choose(td3, obs, true, p, rng, [&](int, const std::array<float, 3>&) { return ++asked, false; });
  EXPECT_EQ(asked, 5);
}

// The in-environment evaluation plays whole episodes greedily and counts them.
TEST(Trainer, EvaluationInTheEnvironmentPlaysWholeEpisodes) {
  TrainParams p = tiny();
  Td3 td3(p.network, Td3Params{}, 2);
  int reported = 0;
  const EnvEvaluation e = evaluate_in_env(&td3, p, 1000000, 2, [&](int done) { reported = done; });
  EXPECT_EQ(e.episodes, 2);
  EXPECT_EQ(reported, 2);
  EXPECT_LE(e.successes, 2);
  EXPECT_GT(e.initial_flow, 0.0);
  EXPECT_GE(e.final_flow, 0.0);
  EXPECT_LE(e.blocked, p.env.max_steps);
}

}  // namespace
}  // namespace exg::reposer_learned
