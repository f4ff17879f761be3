// exg sim snapshot: a scene for a person to look at, without a running system.
#include <filesystem>
#include <iostream>

#include "components/sim/cloud.hpp"
#include "components/sim/depth_noise.hpp"
#include "components/sim/world.hpp"
#include "planners/gripper_facts.hpp"
#include "planners/scene_facts.hpp"
#include "tools/exg/cli_common.hpp"

namespace exg::cli {

namespace {

struct SnapshotOptions {
  uint64_t seed = 0;
  std::string out = "out/snapshot";
  int width = 640, height = 480;
  double voxel_m = 0.005;
  std::string sensor = EXG_SOURCE_DIR "/bringup/params/depth_sensor.yaml";
};

// The perfect and the sensed depth of one camera side by side, on one colour scale.
sim::CameraImage side_by_side(const sim::CameraImage& perfect, const sim::CameraImage& sensed) {
  sim::CameraImage out = perfect;
  out.name = perfect.name + "_compare";
  out.width = 2 * perfect.width;
  out.rgb.assign(3 * static_cast<std::size_t>(out.width) * out.height, 0);
  out.depth.assign(static_cast<std::size_t>(out.width) * out.height, 0.0f);
  for (int r = 0; r < perfect.height; ++r)
    for (int c = 0; c < perfect.width; ++c) {
      const std::size_t from = static_cast<std::size_t>(r) * perfect.width + c, to = static_cast<std::size_t>(r) * out.width + c;
      out.depth[to] = perfect.depth[from];
      out.depth[to + perfect.width] = sensed.depth[from];
      for (int k = 0; k < 3; ++k) out.rgb[3 * to + k] = out.rgb[3 * (to + perfect.width) + k] = perfect.rgb[3 * from + k];
    }
  return out;
}

void snapshot(const SnapshotOptions& o) {
  sim::World world(planners::kSceneFile, planners::default_gripper());
  const auto episode = sim::sample_episode(o.seed);
  world.reset(episode);
  sim::DepthCameras cameras(world.model(), o.width, o.height);
  const auto images = cameras.render(world.data());
  const sim::DepthSensorModel sensor = sim::load_depth_sensor(o.sensor);
  const auto sensed = sim::sense(images, sensor, o.seed, world.time());
  std::filesystem::create_directories(o.out);
  for (std::size_t k = 0; k < images.size(); ++k) {
    sim::write_camera_pngs(o.out, images[k]);
    std::cout << o.out << "/" << images[k].name << "_rgb.png, _depth.png (preview), _depth_mm.png (16-bit mm)\n";
    if (!sensor.enabled) continue;
    sim::write_camera_pngs(o.out, side_by_side(images[k], sensed[k]));
    std::cout << o.out << "/" << images[k].name << "_compare_depth.png: perfect depth (left) and the sensor's (right)\n";
  }
  sim::CloudOptions co;
  co.voxel_m = o.voxel_m;
  co.register_cameras = sensor.miscalibrated();
  const auto cloud = sim::fuse_cloud(sensed, co);
  sim::write_ply(o.out + "/cloud.ply", cloud);
  std::cout << o.out << "/cloud.ply: " << cloud.size() << " points (" << cloud.raw_points << " before cropping and "
            << o.voxel_m * 1000 << " mm voxels), " << (sensor.enabled ? "through the sensor model" : "perfect depth") << "\n";
  if (sensor.enabled) {
    co.register_cameras = false;
    const auto perfect = sim::fuse_cloud(images, co);
    sim::write_ply(o.out + "/cloud_perfect.ply", perfect);
    std::cout << o.out << "/cloud_perfect.ply: " << perfect.size() << " points, perfect depth\n";
  }
  const auto b = world.box_truth();
  std::printf("episode %llu: box %.3f x %.3f x %.3f m, %.3f kg, friction %.2f, %s, at (%.3f, %.3f)\n",
              static_cast<unsigned long long>(o.seed), b.size[0], b.size[1], b.size[2], b.mass, episode.friction,
              episode.placement.c_str(), b.position[0], b.position[1]);
}

}  // namespace

void add_sim_commands(CLI::App& app) {
  auto o = std::make_shared<SnapshotOptions>();
  auto* s = app.add_subcommand("sim", "the simulated world, without a running system");
  s->require_subcommand(1);
  auto* snap = s->add_subcommand("snapshot", "RGB and depth PNGs of every camera and the fused cloud as PLY");
  snap->add_option("--seed", o->seed, "episode seed")->capture_default_str();
  snap->add_option("--out", o->out, "output folder")->capture_default_str();
  snap->add_option("--width", o->width, "image width")->capture_default_str()->check(CLI::Range(16, 1280));
  snap->add_option("--height", o->height, "image height")->capture_default_str()->check(CLI::Range(16, 960));
  snap->add_option("--voxel", o->voxel_m, "voxel leaf of the cloud, m (0: none)")->capture_default_str();
  snap->add_option("--sensor", o->sensor, "depth sensor model (bringup/params/depth_perfect.yaml: none)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  snap->callback([o] { snapshot(*o); });
}

}  // namespace exg::cli
