// The learned reposer's costs: a TD3 update (batch 32) and one decision's forward pass
// for the default network (400 object + 400 background points, 64-wide per-point
// features, 128-wide global) against a quarter-size one (200 + 200 points, 32 / 64),
// with one and with two torch threads; and one training-environment step (a random
// push in the physics model, or the clearance check that blocks it).
//   exg_bench_learned [--json PATH] [Google Benchmark flags]
#include <random>

#include "bench/gbench.hpp"
#include "bench/rows.hpp"

#include "components/reposer_learned/td3.hpp"
#include "components/reposer_learned/train_env.hpp"

using namespace exg;
using namespace exg::reposer_learned;

namespace {

struct Shape {
  int points, object_points, hidden, global;
};
const Shape kShapes[] = {{800, 400, 64, 128}, {400, 200, 32, 64}};

Batch batch_of(const Shape& s, int size) {
  std::mt19937_64 rng(1);
  std::normal_distribution<float> n(0, 0.1f);
  Batch b;
  b.size = size;
  b.points = s.points;
  b.object_points = s.object_points;
  b.features = kFeatures;
  for (int i = 0; i < size * s.points * kFeatures; ++i) {
    b.obs.push_back(n(rng));
    b.next_obs.push_back(n(rng));
  }
  for (int i = 0; i < size; ++i) {
    b.point.push_back(i % s.object_points);
    b.action.insert(b.action.end(), {0.1f, -0.2f, 0.3f});
    b.reward.push_back(-0.1f);
    b.done.push_back(0);
    b.demo.push_back(0);
  }
  return b;
}

// Args: shape, threads.
void BM_update(benchmark::State& st) {
  const Shape& s = kShapes[st.range(0)];
  Td3::set_threads(static_cast<int>(st.range(1)));
  Td3 td3({kFeatures, s.hidden, s.global}, {}, 1);
  const Batch b = batch_of(s, 32);
  for (auto _ : st) benchmark::DoNotOptimize(td3.update(b));
}
BENCHMARK(BM_update)->ArgsProduct({{0, 1}, {1, 2}})->Unit(benchmark::kMillisecond);

void BM_decide(benchmark::State& st) {
  const Shape& s = kShapes[st.range(0)];
  Td3::set_threads(static_cast<int>(st.range(1)));
  Td3 td3({kFeatures, s.hidden, s.global}, {}, 1);
  const Batch b = batch_of(s, 1);
  for (auto _ : st) benchmark::DoNotOptimize(td3.evaluate(b.obs, s.object_points));
}
BENCHMARK(BM_decide)->ArgsProduct({{0, 1}, {1, 2}})->Unit(benchmark::kMillisecond);

// Arg: whether a grasp fitting ends the episode (a grasp check after every push).
void BM_env_step(benchmark::State& st) {
  EnvParams params;
  params.end_when_graspable = st.range(0) != 0;
  TrainEnv env(params);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<float> u(-1, 1);
  uint64_t seed = 1000000;
  int pushed = 0, steps = 0;
  while (!env.reset(seed)) ++seed;
  for (auto _ : st) {
    const int point = std::uniform_int_distribution<int>(0, env.observation().object_points - 1)(rng);
    const auto r = env.step(point, {u(rng), u(rng), u(rng)});
    pushed += r.outcome != "blocked";
    ++steps;
    if (r.done) {
      st.PauseTiming();
      while (!env.reset(++seed)) {}
      st.ResumeTiming();
    }
  }
  st.counters["pushed_share"] = steps ? static_cast<double>(pushed) / steps : 0;
}
BENCHMARK(BM_env_step)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  std::string json;
  const auto m = bench::run_benchmarks(argc, argv, 3, json);
  std::vector<bench::Row> rows;
  const char* shape_names[] = {"default network, 800 points", "quarter network, 400 points"};
  for (const char* what : {"BM_update", "BM_decide"}) {
    const std::string label = std::string(what) == "BM_update" ? "TD3 update, batch 32" : "policy forward pass";
    for (int s = 0; s < 2; ++s) {
      const double one = bench::median_of(m, std::string(what) + "/" + std::to_string(s) + "/1").real_ms;
      const double two = bench::median_of(m, std::string(what) + "/" + std::to_string(s) + "/2").real_ms;
      rows.push_back({label + ", " + shape_names[s] + ", 2 threads", two, "ms", "1 thread", one});
    }
  }
  const auto& env = bench::median_of(m, "BM_env_step/1");
  bench::Row row{"training environment step (random action), with the grasp check", env.real_ms, "ms",
                 "goal flow only", bench::median_of(m, "BM_env_step/0").real_ms};
  row.note = std::to_string(static_cast<int>(100 * env.counters.at("pushed_share"))) + "% pushed, the rest blocked";
  rows.push_back(row);
  bench::append_rows(json, "reposer_learned", rows);
  return 0;
}
