#include "components/sim/cloud.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <pcl/filters/voxel_grid.h>
#include <pcl/common/transforms.h>
#include <pcl/io/ply_io.h>
#include <pcl/io/png_io.h>
#include <pcl/point_types.h>
#include <pcl/registration/transformation_estimation_point_to_plane_lls.h>

namespace exg::sim {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// The rigid motion that puts one camera's points onto the fixture's planes: each
// point near a plane (inside its extent, away from corners) is paired with its foot
// on the plane, and PCL's linearised point-to-plane estimate moves them together;
// the pairing repeats with a narrowing gate. A wall is only paired from the side
// whose face the camera can see: its other face is a wall's thickness away.
Eigen::Matrix4f fixture_registration(const Cloud& cloud, const std::array<double, 3>& camera, const CloudOptions& o) {
  const planners::BinInside& b = o.bin;
  const double x_hi = b.center_x + b.half_x, x_lo = b.center_x - b.half_x;
  const double y_hi = b.center_y + b.half_y, y_lo = b.center_y - b.half_y;
  const double inset = 0.02, z_wall_lo = b.floor_z + inset, z_wall_hi = o.bin.wall_top_z - 0.01;
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / 30000);
  Eigen::Matrix4f total = Eigen::Matrix4f::Identity();
  pcl::registration::TransformationEstimationPointToPlaneLLS<pcl::PointNormal, pcl::PointNormal, float> estimate;
  const bool sees_x_hi = camera[0] < x_hi, sees_x_lo = camera[0] > x_lo;
  const bool sees_y_hi = camera[1] < y_hi, sees_y_lo = camera[1] > y_lo;
  double gate = o.register_gate_m;
  for (int iteration = 0; iteration < 8; ++iteration, gate = std::max(0.004, 0.6 * gate)) {
    pcl::PointCloud<pcl::PointNormal> src, tgt;
    std::size_t per_axis[3] = {0, 0, 0};  // pairs on planes facing x, y, z
    auto pair = [&](const Eigen::Vector3f& p, const Eigen::Vector3f& foot, const Eigen::Vector3f& n) {
      ++per_axis[n.x() != 0 ? 0 : n.y() != 0 ? 1 : 2];
      pcl::PointNormal a, c;
      a.getVector3fMap() = p;
      c.getVector3fMap() = foot;
      c.getNormalVector3fMap() = n;
      src.push_back(a);
      tgt.push_back(c);
    };
    for (std::size_t i = 0; i < cloud.size(); i += stride) {
      const Eigen::Vector3f p = (total * cloud[i].getVector4fMap()).head<3>();
      const bool in_x = p.x() > x_lo + inset && p.x() < x_hi - inset, in_y = p.y() > y_lo + inset && p.y() < y_hi - inset;
      const bool wall_z = p.z() > z_wall_lo && p.z() < z_wall_hi;
      if (in_x && in_y && std::abs(p.z() - b.floor_z) < gate)
        pair(p, {p.x(), p.y(), static_cast<float>(b.floor_z)}, Eigen::Vector3f::UnitZ());
      else if (sees_x_hi && in_y && wall_z && std::abs(p.x() - x_hi) < gate)
        pair(p, {static_cast<float>(x_hi), p.y(), p.z()}, -Eigen::Vector3f::UnitX());
      else if (sees_x_lo && in_y && wall_z && std::abs(p.x() - x_lo) < gate)
        pair(p, {static_cast<float>(x_lo), p.y(), p.z()}, Eigen::Vector3f::UnitX());
      else if (sees_y_hi && in_x && wall_z && std::abs(p.y() - y_hi) < gate)
        pair(p, {p.x(), static_cast<float>(y_hi), p.z()}, -Eigen::Vector3f::UnitY());
      else if (sees_y_lo && in_x && wall_z && std::abs(p.y() - y_lo) < gate)
        pair(p, {p.x(), static_cast<float>(y_lo), p.z()}, Eigen::Vector3f::UnitY());
    }
    // Planes facing one or two ways leave the motion along them free (the solve would
    // be singular): without each of the three in view, the camera is left as it is.
    if (per_axis[0] < 50 || per_axis[1] < 50 || per_axis[2] < 50) break;
    Eigen::Matrix4f step;
    estimate.estimateRigidTransformation(src, tgt, step);
    total = step * total;
  }
  return total;
}

}  // namespace

FusedCloud fuse_cloud(const std::vector<CameraImage>& images, const CloudOptions& o) {
  FusedCloud out;
  std::vector<Cloud::Ptr> per_camera;
  for (const auto& img : images) {
    out.camera_origins.push_back({img.position[0], img.position[1], img.position[2]});
    const auto pts = depth_to_points(img, o.max_depth_m);
    out.raw_points += pts.size() / 3;
    auto& cam = per_camera.emplace_back(pcl::make_shared<Cloud>());
    for (std::size_t i = 0; i + 2 < pts.size(); i += 3) {
      const float x = pts[i], y = pts[i + 1], z = pts[i + 2];
      if (x < o.crop_min[0] || x > o.crop_max[0] || y < o.crop_min[1] || y > o.crop_max[1] || z < o.crop_min[2] ||
          z > o.crop_max[2])
        continue;
      cam->push_back(pcl::PointXYZ(x, y, z));
    }
  }
  auto cropped = pcl::make_shared<Cloud>();
  for (std::size_t k = 0; k < per_camera.size(); ++k) {
    double shift = 0;
    if (o.register_cameras) {
      const Eigen::Matrix4f T = fixture_registration(*per_camera[k], out.camera_origins[k], o);
      Cloud moved;
      pcl::transformPointCloud(*per_camera[k], moved, T);
      for (std::size_t i = 0; i < moved.size(); ++i) {
        const auto &a = moved[i], &b = (*per_camera[k])[i];
        shift += std::hypot(a.x - b.x, a.y - b.y, a.z - b.z);
      }
      shift /= std::max<std::size_t>(1, moved.size());
      *per_camera[k] = std::move(moved);
    }
    out.registration_shift_m.push_back(shift);
    *cropped += *per_camera[k];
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
