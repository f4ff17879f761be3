// Physics steps per second of the sim component (a 10 s joint trajectory through its
// execute service over DDS, in-process container) against a bare mj_step loop on the
// same model and episode; render time per camera and per fused cloud.
//   exg_bench_sim [--json PATH] [Google Benchmark flags]
#include <cstdio>

#include <spdlog/spdlog.h>

#include "bench/gbench.hpp"
#include "bench/rows.hpp"
#include "components/sim/cloud.hpp"
#include "components/sim/depth_noise.hpp"
#include "components/sim/world.hpp"
#include "runtime/container/container.hpp"

using namespace std::chrono;
using namespace exg;

namespace {

constexpr double kSimSeconds = 10.0;
const std::string kScene = EXG_SOURCE_DIR "/models/scene.xml";

// The bare loop: the episode's model stepped by mj_step alone, controls frozen at the
// holding torques the sim computed last (the arm stays put, the box rests on the
// floor: the contacts of the component's run).
void BM_bare_mj_step(benchmark::State& state) {
  sim::World world(kScene);
  world.reset(sim::sample_episode(1));
  const mjModel* m = world.model();
  const int steps = static_cast<int>(kSimSeconds / m->opt.timestep);
  for (auto _ : state) {
    state.PauseTiming();
    mjData* d = mj_copyData(nullptr, m, world.data());
    state.ResumeTiming();
    for (int i = 0; i < steps; ++i) mj_step(m, d);
    state.PauseTiming();
    mj_deleteData(d);
    state.ResumeTiming();
  }
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate);
}

// The component: reset to the same episode, then a trajectory of kSimSeconds to a
// pose, timed from the request to the reply (steps counted from the sim time it reports).
void BM_sim_component(benchmark::State& state) {
  container::Container c("bench_sim");
  c.load(container::parse_specs(
      YAML::Load("[{type: sim::Sim, name: sim, state: active, params: {publish_rate_hz: 0}}]"))[0]);
  dds::Participant pp("bench");
  dds::Client<msg::ResetRequest, msg::ResetReply> reset(pp, "exg/sim/reset");
  dds::Client<msg::ExecuteRequest, msg::ExecuteReply> execute(pp, "exg/sim/execute");
  msg::ExecuteRequest req;
  req.kind = msg::ExecuteKind::EXECUTE_TRAJECTORY;
  msg::TrajectoryPoint p{};
  p.time_from_start = kSimSeconds;
  p.positions = {0.4, -0.5, 0.2, -2.0, 0.1, 1.6, 0.6};
  req.trajectory.points = {p};
  const double timestep = sim::World(kScene).timestep();
  double steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    reset.call(msg::ResetRequest{{}, 1}, seconds(30));
    state.ResumeTiming();
    const double sim_s = execute.call(req, seconds(120)).sim_duration;
    steps += sim_s / timestep;
  }
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
}

void BM_render_camera(benchmark::State& state) {
  sim::World world(kScene);
  world.reset(sim::sample_episode(1));
  sim::DepthCameras cams(world.model(), 640, 480);
  std::size_t n = 0;
  for (auto _ : state) n = cams.render(world.data()).size();
  state.counters["cameras"] = static_cast<double>(n);
}

void BM_fuse_cloud(benchmark::State& state) {
  sim::World world(kScene);
  world.reset(sim::sample_episode(1));
  sim::DepthCameras cams(world.model(), 640, 480);
  const auto images = cams.render(world.data());
  std::size_t points = 0;
  for (auto _ : state) points = sim::fuse_cloud(images, {}).size();
  state.counters["points"] = static_cast<double>(points);
}

// The same cameras through the default depth sensor model: the pixel effects, the
// fixture registration of each camera, and the fusion of a larger cloud.
void BM_sense_and_fuse(benchmark::State& state) {
  sim::World world(kScene);
  world.reset(sim::sample_episode(1));
  sim::DepthCameras cams(world.model(), 640, 480);
  const auto images = cams.render(world.data());
  const sim::DepthSensorModel sensor = sim::load_depth_sensor(EXG_SOURCE_DIR "/bringup/params/depth_sensor.yaml");
  sim::CloudOptions o;
  o.register_cameras = sensor.miscalibrated();
  std::size_t points = 0;
  for (auto _ : state) points = sim::fuse_cloud(sim::sense(images, sensor, 1, world.time()), o).size();
  state.counters["points"] = static_cast<double>(points);
}

}  // namespace

BENCHMARK(BM_bare_mj_step)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_sim_component)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_render_camera)->Unit(benchmark::kMillisecond)->Iterations(10)->UseRealTime();
BENCHMARK(BM_fuse_cloud)->Unit(benchmark::kMillisecond)->Iterations(10)->UseRealTime();
BENCHMARK(BM_sense_and_fuse)->Unit(benchmark::kMillisecond)->Iterations(10)->UseRealTime();

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);  // the component's lifecycle, every repetition
  std::string json;
  const auto m = bench::run_benchmarks(argc, argv, 7, json);
  auto bare = bench::median_of(m, "BM_bare_mj_step"), comp = bench::median_of(m, "BM_sim_component");
  auto render = bench::median_of(m, "BM_render_camera"), fuse = bench::median_of(m, "BM_fuse_cloud");
  auto sensed = bench::median_of(m, "BM_sense_and_fuse");
  bench::Row steps{"physics steps/s, sim component over DDS", comp.counters["steps_per_s"], "steps/s",
                   "bare mj_step loop", bare.counters["steps_per_s"]};
  steps.ratio_min = 0.9;
  bench::append_rows(json, "sim",
                     {steps,
                      {"render one depth camera 640x480", render.real_ms / render.counters["cameras"], "ms"},
                      {"fuse 3 cameras into one cloud (5 mm voxels)", fuse.real_ms, "ms", "", NAN, {}, {}, {}, {},
                       std::to_string(static_cast<int>(fuse.counters["points"])) + " points"},
                      {"sense (depth sensor model) and fuse 3 cameras", sensed.real_ms, "ms", "perfect depth fused",
                       fuse.real_ms, {}, {}, {}, {}, std::to_string(static_cast<int>(sensed.counters["points"])) + " points"}});
  return 0;
}
