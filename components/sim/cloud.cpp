#include "components/sim/cloud.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <pcl/filters/voxel_grid.h>
#include <pcl/io/ply_io.h>
#include <pcl/io/png_io.h>
#include <pcl/point_types.h>

namespace exg::sim {

FusedCloud fuse_cloud(const std::vector<CameraImage>& images, const CloudOptions& o) {
  FusedCloud out;
  auto cropped = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& img : images) {
    out.camera_origins.push_back({img.position[0], img.position[1], img.position[2]});
    const auto pts = depth_to_points(img, o.max_depth_m);
    out.raw_points += pts.size() / 3;
    for (std::size_t i = 0; i + 2 < pts.size(); i += 3) {
      const float x = pts[i], y = pts[i + 1], z = pts[i + 2];
      if (x < o.crop_min[0] || x > o.crop_max[0] || y < o.crop_min[1] || y > o.crop_max[1] || z < o.crop_min[2] ||
          z > o.crop_max[2])
        continue;
      cropped->push_back(pcl::PointXYZ(x, y, z));
    }
  }
  pcl::PointCloud<pcl::PointXYZ> result;
  if (o.voxel_m > 0 && !cropped->empty()) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cropped);
    grid.setLeafSize(o.voxel_m, o.voxel_m, o.voxel_m);
    grid.filter(result);
  } else {
    result = *cropped;
  }
  out.xyz.reserve(3 * result.size());
  for (const auto& p : result) {
    out.xyz.push_back(p.x);
    out.xyz.push_back(p.y);
    out.xyz.push_back(p.z);
  }
  return out;
}

void write_ply(const std::string& path, const FusedCloud& cloud) {
  pcl::PointCloud<pcl::PointXYZ> pc;
  for (std::size_t i = 0; i + 2 < cloud.xyz.size(); i += 3)
    pc.push_back(pcl::PointXYZ(cloud.xyz[i], cloud.xyz[i + 1], cloud.xyz[i + 2]));
  if (pc.empty() || pcl::io::savePLYFileBinary(path, pc) != 0)
    throw std::runtime_error("cannot write " + path + (pc.empty() ? " (the cloud is empty)" : ""));
}

void write_camera_pngs(const std::string& dir, const CameraImage& img) {
  std::filesystem::create_directories(dir);
  const std::string base = dir + "/" + img.name;
  pcl::io::saveRgbPNGFile(base + "_rgb.png", img.rgb.data(), img.width, img.height);
  std::vector<unsigned short> mm(img.depth.size());
  std::vector<unsigned char> preview(img.depth.size());
  float lo = 1e9f, hi = 0;
  for (float d : img.depth)
    if (d > 0) lo = std::min(lo, d), hi = std::max(hi, d);
  for (std::size_t i = 0; i < img.depth.size(); ++i) {
    mm[i] = static_cast<unsigned short>(std::clamp(img.depth[i] * 1000.0f, 0.0f, 65535.0f));
    // Near is bright, far is dark, nothing is black.
    preview[i] = img.depth[i] > 0 && hi > lo ? static_cast<unsigned char>(255 - 215 * (img.depth[i] - lo) / (hi - lo)) : 0;
  }
  pcl::io::saveShortPNGFile(base + "_depth_mm.png", mm.data(), img.width, img.height, 1);
  pcl::io::saveCharPNGFile(base + "_depth.png", preview.data(), img.width, img.height, 1);
}

}  // namespace exg::sim
