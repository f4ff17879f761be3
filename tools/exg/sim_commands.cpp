// exg sim snapshot: a scene for a person to look at, without a running system.
#include <filesystem>
#include <iostream>

#include "components/sim/cloud.hpp"
#include "components/sim/world.hpp"
#include "tools/exg/cli_common.hpp"

namespace exg::cli {

namespace {

struct SnapshotOptions {
  uint64_t seed = 0;
  std::string out = "out/snapshot";
  int width = 640, height = 480;
  double voxel_m = 0.005;
};

void snapshot(const SnapshotOptions& o) {
  sim::World world(EXG_SOURCE_DIR "/models/scene.xml", sim::GripperParams{});
  const auto episode = sim::sample_episode(o.seed);
  world.reset(episode);
  sim::DepthCameras cameras(world.model(), o.width, o.height);
  const auto images = cameras.render(world.data());
  std::filesystem::create_directories(o.out);
  for (const auto& img : images) {
    sim::write_camera_pngs(o.out, img);
    std::cout << o.out << "/" << img.name << "_rgb.png, _depth.png (preview), _depth_mm.png (16-bit mm)\n";
  }
  sim::CloudOptions co;
  co.voxel_m = o.voxel_m;
  const auto cloud = sim::fuse_cloud(images, co);
  sim::write_ply(o.out + "/cloud.ply", cloud);
  std::cout << o.out << "/cloud.ply: " << cloud.size() << " points (" << cloud.raw_points << " before cropping and "
            << o.voxel_m * 1000 << " mm voxels)\n";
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
  snap->callback([o] { snapshot(*o); });
}

}  // namespace exg::cli
