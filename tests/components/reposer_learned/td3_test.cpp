#include "components/reposer_learned/td3.hpp"

#include <cmath>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

namespace exg::reposer_learned {
namespace {

constexpr int kPoints = 12, kObject = 6, kFeatures = 10;

// A batch of `size` random observations, acting at random object points.
Batch random_batch(int size, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> n(0, 1);
  std::uniform_real_distribution<float> u(-1, 1);
  Batch b;
  b.size = size;
  b.points = kPoints;
  b.object_points = kObject;
  b.features = kFeatures;
  for (int i = 0; i < size * kPoints * kFeatures; ++i) {
    b.obs.push_back(n(rng));
    b.next_obs.push_back(n(rng));
  }
  for (int i = 0; i < size; ++i) {
    b.point.push_back(static_cast<int64_t>(rng() % kObject));
    for (int k = 0; k < 3; ++k) b.action.push_back(u(rng));
    b.reward.push_back(0);
    b.done.push_back(1);
    b.demo.push_back(0);
  }
  return b;
}

double mean_abs_error(const std::vector<float>& q, const std::vector<float>& target) {
  double e = 0;
  for (std::size_t i = 0; i < q.size(); ++i) e += std::abs(q[i] - target[i]);
  return e / static_cast<double>(q.size());
}

// The random features here are of unit scale already, lengths included.
NetworkConfig small_network() { return NetworkConfig{kFeatures, 32, 32, 1.0}; }

// Terminal transitions: the target is the reward itself, so Q must move to it.
TEST(Td3, UpdatesMoveBothCriticsTowardsTheTarget) {
  Td3::set_threads(1);
  Batch b = random_batch(32, 1);
  for (int i = 0; i < b.size; ++i) b.reward[static_cast<std::size_t>(i)] = -0.5f + 0.03f * static_cast<float>(i);
  Td3 td3(small_network(), Td3Params{}, 3);
  const auto before = td3.q_values(b);
  const double e1 = mean_abs_error(before[0], b.reward), e2 = mean_abs_error(before[1], b.reward);
  for (int i = 0; i < 300; ++i) td3.update(b);
  const auto after = td3.q_values(b);
  EXPECT_LT(mean_abs_error(after[0], b.reward), 0.25 * e1);
  EXPECT_LT(mean_abs_error(after[1], b.reward), 0.25 * e2);
  EXPECT_EQ(td3.updates(), 300);
}

// One state, a reward that is best for one motion: the actor learns that motion.
TEST(Td3, TheActorClimbsTheCritic) {
  Td3::set_threads(1);
  const std::array<float, 3> best{0.5f, -0.3f, 0.2f};
  Batch b = random_batch(64, 2);
  std::copy(b.obs.begin(), b.obs.begin() + kPoints * kFeatures, b.obs.begin());
  for (int i = 1; i < b.size; ++i)
    std::copy(b.obs.begin(), b.obs.begin() + kPoints * kFeatures, b.obs.begin() + i * kPoints * kFeatures);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-1, 1);
  Td3Params p;
  p.actor_lr = p.critic_lr = 1e-3;
  p.actor_start = 300;
  Td3 td3(small_network(), p, 4);
  const std::vector<float> state(b.obs.begin(), b.obs.begin() + kPoints * kFeatures);
  auto distance = [&] {
    const auto m = td3.evaluate(state, kObject).motion;
    double d = 0;
    for (const auto& a : m) d += std::hypot(a[0] - best[0], a[1] - best[1], a[2] - best[2]);
    return d / static_cast<double>(m.size());
  };
  const double before = distance();
  for (int it = 0; it < 900; ++it) {
    for (int i = 0; i < b.size; ++i) {
      double r = 0;
      for (int k = 0; k < 3; ++k) {
        const float a = u(rng);
        b.action[static_cast<std::size_t>(3 * i + k)] = a;
        r -= (a - best[static_cast<std::size_t>(k)]) * (a - best[static_cast<std::size_t>(k)]);
      }
      b.reward[static_cast<std::size_t>(i)] = static_cast<float>(r);
    }
    td3.update(b);
  }
  EXPECT_LT(distance(), 0.5 * before);
  EXPECT_LT(distance(), 0.25);
}

TEST(Td3, DemonstrationsPullTheActor) {
  Td3::set_threads(1);
  Batch b = random_batch(16, 6);
  for (int i = 0; i < b.size; ++i) {
    b.demo[static_cast<std::size_t>(i)] = 1;
    b.action[static_cast<std::size_t>(3 * i)] = 0.8f;
    b.action[static_cast<std::size_t>(3 * i + 1)] = -0.8f;
    b.action[static_cast<std::size_t>(3 * i + 2)] = 0.0f;
  }
  Td3Params p;
  p.bc_weight = 10;
  p.actor_lr = 1e-3;
  Td3 td3(small_network(), p, 7);
  for (int i = 0; i < 300; ++i) td3.update(b);
  const std::vector<float> state(b.obs.begin(), b.obs.begin() + kPoints * kFeatures);
  const auto m = td3.evaluate(state, kObject).motion[static_cast<std::size_t>(b.point[0])];
  EXPECT_NEAR(m[0], 0.8, 0.2);
  EXPECT_NEAR(m[1], -0.8, 0.2);
}

// Demonstrations at one point of each observation, the reward no help (all zero): the
// large-margin term alone makes each observation's demonstrated point its best.
TEST(Td3, TheMarginTermTeachesThePointChoice) {
  Td3::set_threads(1);
  Batch b = random_batch(16, 8);  // positions (the first features) about a metre apart
  for (int i = 0; i < b.size; ++i) b.demo[static_cast<std::size_t>(i)] = 1;
  Td3Params p;
  p.margin_weight = 1;
  p.margin = 0.1;
  p.critic_lr = 1e-3;
  Td3 td3(small_network(), p, 9);
  for (int i = 0; i < 400; ++i) td3.update(b);
  int best_is_demo = 0;
  for (int i = 0; i < b.size; ++i) {
    const std::vector<float> state(b.obs.begin() + i * kPoints * kFeatures, b.obs.begin() + (i + 1) * kPoints * kFeatures);
    const auto q = td3.evaluate(state, kObject).q;
    best_is_demo += std::max_element(q.begin(), q.end()) - q.begin() == b.point[static_cast<std::size_t>(i)];
  }
  EXPECT_GE(best_is_demo, 14) << "of 16";
}

TEST(Td3, ACheckpointRoundTripsBitForBit) {
  Td3::set_threads(1);
  const auto dir = std::filesystem::temp_directory_path() / ("td3_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string a = (dir / "a.pt").string(), b = (dir / "b.pt").string();
  Td3Params p;
  p.gamma = 0.9;
  Td3 td3(small_network(), p, 8);
  const Batch batch = random_batch(8, 9);
  for (int i = 0; i < 5; ++i) td3.update(batch);
  td3.save(a);
  const auto loaded = Td3::load(a);
  EXPECT_EQ(loaded->updates(), 5);
  EXPECT_EQ(loaded->network().hidden, 32);
  const std::vector<float> state(batch.obs.begin(), batch.obs.begin() + kPoints * kFeatures);
  const auto s1 = td3.evaluate(state, kObject), s2 = loaded->evaluate(state, kObject);
  EXPECT_EQ(s1.q, s2.q);
  EXPECT_EQ(s1.motion, s2.motion);
  EXPECT_EQ(td3.q_values(batch), loaded->q_values(batch));
  // The targets and the optimisers' state came back too: the next update is the same.
  Td3::seed(10);
  const auto u1 = td3.update(batch);
  Td3::seed(10);
  const auto u2 = loaded->update(batch);
  EXPECT_EQ(u1.critic_loss, u2.critic_loss);
  EXPECT_EQ(td3.evaluate(state, kObject).q, loaded->evaluate(state, kObject).q);
  loaded->save(b);
  EXPECT_EQ(Td3::load(b)->evaluate(state, kObject).q, loaded->evaluate(state, kObject).q);
  std::filesystem::remove_all(dir);
}

TEST(Td3, BadCheckpointsAndBatchesAreErrors) {
  EXPECT_THROW(Td3::load("/nonexistent/policy.pt"), std::runtime_error);
  Td3 td3(small_network(), Td3Params{}, 1);
  Batch b = random_batch(4, 1);
  b.point[0] = kObject;  // a background point
  EXPECT_THROW(td3.update(b), std::invalid_argument);
  b = random_batch(4, 1);
  b.obs.pop_back();
  EXPECT_THROW(td3.update(b), std::invalid_argument);
  EXPECT_THROW(td3.evaluate(std::vector<float>(15), 1), std::invalid_argument);
}

}  // namespace
}  // namespace exg::reposer_learned
