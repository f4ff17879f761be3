// Latency of perception, planar grasp detection (the certification), 6-DoF grasp
// sampling and pose reasoning against the size of the scene cloud: the cameras' fused
// cloud on voxel grids that give 5k, 20k and 80k points, and the sim's default cloud
// (5 mm voxels). Each iteration takes the next of a few seeded episodes.
//   exg_bench_perception [--json PATH] [Google Benchmark flags]
#include <cmath>
#include <map>

#include "bench/gbench.hpp"
#include "bench/rows.hpp"
#include "components/grasping/planar.hpp"
#include "components/perception/perception.hpp"
#include "components/pose_reasoner/pose_reasoner.hpp"
#include "components/sim/cloud.hpp"
#include "components/sim/world.hpp"

using namespace exg;

namespace {

constexpr int kEpisodes = 5;
constexpr int kDefaultSize = 0;  // the benchmark argument meaning "the sim's default cloud"

// Per episode: the cameras' images, and the default cloud.
struct Scenes {
  std::vector<std::vector<sim::CameraImage>> images;
  Scenes() {
    sim::World world(EXG_SOURCE_DIR "/models/scene.xml");
    sim::DepthCameras cams(world.model(), 640, 480);
    for (int s = 0; s < kEpisodes; ++s) {
      world.reset(sim::sample_episode(static_cast<uint64_t>(s)));
      images.push_back(cams.render(world.data()));
    }
  }
};

const Scenes& scenes() {
  static const Scenes s;
  return s;
}

// Episode k's cloud with about n points (0: the sim's default cloud): the fused cloud
// with the voxel size that gives n points (bisection, within 3 %), as the sim would
// make it with a coarser or finer grid.
std::vector<float> cloud(int k, int n) {
  const auto& images = scenes().images[k];
  if (n == kDefaultSize) return sim::fuse_cloud(images, {}).xyz;
  sim::CloudOptions o;
  double lo = 0.0005, hi = 0.05;
  std::vector<float> best;
  for (int i = 0; i < 30; ++i) {
    o.voxel_m = std::sqrt(lo * hi);
    auto c = sim::fuse_cloud(images, o);
    const double size = static_cast<double>(c.size());
    best = std::move(c.xyz);
    if (std::abs(size - n) < 0.03 * n) break;
    (size > n ? lo : hi) = o.voxel_m;
  }
  return best;
}

struct Models {
  planners::RobotModel robot{EXG_SOURCE_DIR "/models/panda.xml"};
  planners::CollisionWorld world{EXG_SOURCE_DIR "/models/scene.xml"};
  grasping::HandModel hand{robot};
};

Models& models() {
  static Models m;
  return m;
}

// The episodes' clouds of one size and what perception makes of them, or why it could
// not: made once per size, for every stage and repetition.
struct Prepared {
  std::vector<std::vector<float>> clouds;
  std::vector<perception::ObjectEstimate> objects;
  std::string error;
};

const Prepared& prepared(int n) {
  static std::map<int, Prepared> cache;
  if (auto it = cache.find(n); it != cache.end()) return it->second;
  Prepared& p = cache[n];
  try {
    for (int k = 0; k < kEpisodes; ++k) {
      p.clouds.push_back(cloud(k, n));
      p.objects.push_back(perception::estimate_object(p.clouds.back()));
    }
  } catch (const std::exception& e) {
    p.error = e.what();
  }
  return p;
}

enum class Stage { perceive, planar, six_dof, reason };

void run_stage(benchmark::State& state, Stage stage) {
  const Prepared& in = prepared(static_cast<int>(state.range(0)));
  if (!in.error.empty()) {
    state.SkipWithError(in.error.c_str());
    for (auto _ : state) {
    }
    return;
  }
  Models& m = models();
  double points = 0;
  int k = 0;
  for (auto _ : state) {
    const auto& obj = in.objects[k];
    switch (stage) {
      case Stage::perceive: benchmark::DoNotOptimize(perception::estimate_object(in.clouds[k])); break;
      case Stage::planar:
        benchmark::DoNotOptimize(grasping::detect_planar_grasps(obj.visible, obj.visible_normals, obj.floor_z));
        break;
      case Stage::six_dof:
        state.PauseTiming();
        m.world.set_object({obj.box_pose, obj.box_size});
        state.ResumeTiming();
        benchmark::DoNotOptimize(
            grasping::sample_antipodal_grasps(obj.completed, obj.completed_normals, m.hand, m.world));
        break;
      case Stage::reason:
        state.PauseTiming();
        m.world.set_object({obj.box_pose, obj.box_size});
        state.ResumeTiming();
        benchmark::DoNotOptimize(pose_reasoner::reason_goal(obj.box_pose, obj.box_size, m.robot, m.world, m.hand));
        break;
    }
    points += static_cast<double>(in.clouds[k].size() / 3);
    k = (k + 1) % kEpisodes;
  }
  state.counters["points"] = benchmark::Counter(points, benchmark::Counter::kAvgIterations);
}

void BM_perceive(benchmark::State& s) { run_stage(s, Stage::perceive); }
void BM_planar(benchmark::State& s) { run_stage(s, Stage::planar); }
void BM_six_dof(benchmark::State& s) { run_stage(s, Stage::six_dof); }
void BM_reason(benchmark::State& s) { run_stage(s, Stage::reason); }

const std::vector<int64_t> kSizes{5000, 20000, 80000, kDefaultSize};

}  // namespace

BENCHMARK(BM_perceive)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond)->Iterations(kEpisodes)->UseRealTime();
BENCHMARK(BM_planar)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond)->Iterations(kEpisodes)->UseRealTime();
BENCHMARK(BM_six_dof)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond)->Iterations(kEpisodes)->UseRealTime();
BENCHMARK(BM_reason)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond)->Iterations(kEpisodes)->UseRealTime();

int main(int argc, char** argv) {
  std::string json;
  const auto m = bench::run_benchmarks(argc, argv, 3, json);
  std::vector<bench::Row> rows;
  const std::vector<std::pair<std::string, std::string>> stages{{"BM_perceive", "perception"},
                                                                 {"BM_planar", "planar grasp detection"},
                                                                 {"BM_six_dof", "6-DoF grasp sampling"},
                                                                 {"BM_reason", "pose reasoning"}};
  for (const auto& [name, label] : stages) {
    for (const int64_t n : kSizes) {
      const std::string figure =
          label + ", " + (n == kDefaultSize ? "default cloud" : std::to_string(n / 1000) + "k points");
      const auto it = m.find(name + "/" + std::to_string(n));
      if (it == m.end()) {  // perception failed on that cloud
        rows.push_back({figure, NAN, "ms", "", NAN, {}, {}, {}, {}, "failed: " + prepared(static_cast<int>(n)).error});
        continue;
      }
      const auto& r = it->second;
      bench::Row row{figure, r.real_ms, "ms"};
      if (n == kDefaultSize) {
        row.note = std::to_string(static_cast<int>(r.counters.at("points"))) + " points";
        if (name == "BM_perceive" || name == "BM_reason") row.max = 30;
      }
      rows.push_back(row);
    }
  }
  bench::append_rows(json, "perception", rows);
  return 0;
}
