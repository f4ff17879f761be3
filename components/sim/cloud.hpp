// Fuses the cameras' points into one cloud: crop to the workspace, optionally
// register each camera to the cell's fixture (the bin's floor and inner walls, whose
// places are known), so that no camera's calibration error tears an object in two,
// then a PCL voxel grid. Also writes clouds and images for people to look at.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "components/sim/cameras.hpp"
#include "components/sim/episode.hpp"

namespace exg::sim {

struct CloudOptions {
  double voxel_m = 0.005;                       // voxel grid leaf size (0: none)
  double max_depth_m = 3.0;                     // ignore returns farther than this
  std::array<double, 3> crop_min{0.15, -0.4, -0.03};  // workspace box, world frame
  std::array<double, 3> crop_max{0.85, 0.4, 0.5};
  // Align each camera's points to the bin's known planes (point-to-plane ICP): for
  // cameras whose extrinsics are off by a few millimetres and a fraction of a degree.
  bool register_cameras = false;
  planners::BinInside bin = planners::default_scene().bin;  // where the fixture is
  double register_gate_m = 0.015;               // a point this near a plane is on it (first pass)
};

struct FusedCloud {
  std::vector<float> xyz;  // x0 y0 z0 x1 y1 z1 ...
  std::vector<std::array<double, 3>> camera_origins;
  std::size_t raw_points = 0;  // before cropping and downsampling
  std::vector<double> registration_shift_m;  // per camera: how far registration moved its points, on average
  std::size_t size() const { return xyz.size() / 3; }
};

FusedCloud fuse_cloud(const std::vector<CameraImage>& images, const CloudOptions& options);

// Binary PLY. @throws std::runtime_error when the file cannot be written.
void write_ply(const std::string& path, const FusedCloud& cloud);
// 8-bit RGB PNG, 16-bit depth PNG in millimetres, and an 8-bit depth preview.
void write_camera_pngs(const std::string& dir, const CameraImage& image);

}  // namespace exg::sim
