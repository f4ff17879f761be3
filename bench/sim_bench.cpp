// Physics steps per second of the sim component (a 4 s joint trajectory through
// its execute service over DDS) against a bare mj_step loop on the same model, in
// the same run; and render time per camera and per fused cloud. Medians of REPS.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "components/sim/cloud.hpp"
#include "components/sim/world.hpp"
#include "runtime/container/container.hpp"

using namespace std::chrono;
using namespace exg;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <class F>
double seconds_of(F&& f) {
  const auto t0 = steady_clock::now();
  f();
  return duration<double>(steady_clock::now() - t0).count();
}

}  // namespace

int main() {
  constexpr int kReps = 7;
  constexpr double kSimSeconds = 4.0;
  const std::string scene = EXG_SOURCE_DIR "/models/scene.xml";

  // Bare loop: the same model and episode, stepped by mj_step alone with the
  // controls frozen at the holding torques the sim computed last (the arm stays
  // put, and the contacts are the box's on the floor, as in the component's run).
  // The two alternate, so both see the same background load.
  sim::World base(scene, {});
  const mjModel* m = base.model();
  const int steps = static_cast<int>(kSimSeconds / m->opt.timestep);
  std::vector<double> bare, comp, render, fuse;
  container::Container c("bench_sim");
  c.load(container::parse_specs(YAML::Load("[{type: sim::Sim, name: sim, state: active, params: {publish_rate_hz: 0}}]"))[0]);
  dds::Participant pp("bench");
  dds::Client<msg::ResetRequest, msg::ResetReply> reset(pp, "exg/sim/reset");
  dds::Client<msg::ExecuteRequest, msg::ExecuteReply> execute(pp, "exg/sim/execute");
  for (int r = 0; r < kReps; ++r) {
    base.reset(sim::sample_episode(static_cast<uint64_t>(r)));
    mjData* d = mj_copyData(nullptr, m, base.data());
    bare.push_back(steps / seconds_of([&] {
                     for (int i = 0; i < steps; ++i) mj_step(m, d);
                   }));
    mj_deleteData(d);

    reset.call(msg::ResetRequest{{}, static_cast<uint64_t>(r)}, seconds(30));
    msg::ExecuteRequest req;
    req.kind = msg::ExecuteKind::EXECUTE_TRAJECTORY;
    msg::TrajectoryPoint p{};
    p.time_from_start = kSimSeconds - 1.0;  // then held: the settle time makes up the rest
    p.positions = {0.4, -0.5, 0.2, -2.0, 0.1, 1.6, 0.6};
    req.trajectory.points = {p};
    double sim_s = 0;
    const double wall = seconds_of([&] { sim_s = execute.call(req, seconds(120)).sim_duration; });
    comp.push_back(sim_s / m->opt.timestep / wall);
  }

  sim::World world(scene, {});
  world.reset(sim::sample_episode(1));
  sim::DepthCameras cams(world.model(), 640, 480);
  for (int r = 0; r < kReps; ++r) {
    std::vector<sim::CameraImage> images;
    render.push_back(seconds_of([&] { images = cams.render(world.data()); }) / images.size());
    fuse.push_back(seconds_of([&] { sim::fuse_cloud(images, {}); }));
  }
  const auto cloud = sim::fuse_cloud(cams.render(world.data()), {});

  std::printf("%-44s %14s\n", "figure (median of 7)", "value");
  std::printf("%-44s %14.0f\n", "bare mj_step loop, steps/s", median(bare));
  std::printf("%-44s %14.0f\n", "sim component execute over DDS, steps/s", median(comp));
  std::printf("%-44s %14.2f\n", "ratio component / bare", median(comp) / median(bare));
  std::printf("%-44s %14.1f\n", "render per camera 640x480, ms", 1000 * median(render));
  std::printf("%-44s %14.1f\n", "fuse 3 cameras + 5 mm voxel grid, ms", 1000 * median(fuse));
  std::printf("%-44s %14zu\n", "fused cloud points", cloud.size());
  return 0;
}
