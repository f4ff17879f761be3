// From the fused cloud of the scene to the object: crop to the bin, drop the bin's
// floor and walls (nominal geometry, refined by RANSAC), cluster, keep the object,
// estimate normals, fit an oriented box (robust to the unseen bottom and to faces
// hidden against a wall) and sample its whole surface as the completed object.
// With a noisy sensor (PerceptionParams::depth_sigma_m), the margins follow the
// noise. Shapes that are not boxes fall back to extruding the visible points down to the
// support plane. No DDS.
#pragma once
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "planners/scene_facts.hpp"

namespace exg::perception {

struct PerceptionParams {
  planners::BinInside bin = planners::default_scene().bin;  // nominal: RANSAC refines the floor and walls
  double wall_margin_m = 0.003;      // points this close to a wall's inner face are wall
  double floor_margin_m = 0.002;     // ... or to the floor plane (the sim's depth is exact; raise for real sensors)
  double max_height_m = 0.35;        // above the floor; the hand above the bin is ignored
  double cluster_tolerance_m = 0.012;
  int min_cluster_points = 60;
  double normal_radius_m = 0.015;
  double completion_spacing_m = 0.005;
  double box_residual_limit_m = 0.006;  // a worse box fit falls back to extrusion
  std::size_t max_points = 2000000;     // refuse larger clouds
  // The depth sensor's axial noise (sigma) at the bin, 0 for perfect depth. Margins
  // and plane thresholds grow with it, stray points are removed, and a face's place
  // is the median of its points rather than their extreme.
  double depth_sigma_m = 0;
};

// The axial noise at the bin of cameras at `camera_origins` whose sigma is
// `axial_noise_at_1m_m` * z^2: that of the farthest camera, the noisiest.
double depth_sigma_at_bin(double axial_noise_at_1m_m, const std::vector<Eigen::Vector3d>& camera_origins,
                          const planners::BinInside& bin);

struct ObjectEstimate {
  std::vector<float> visible;          // xyz of the object's observed points
  std::vector<float> visible_normals;  // outward unit normals, same layout
  std::vector<float> completed;        // xyz sampled over the whole estimated surface
  std::vector<float> completed_normals;  // outward normals of `completed`
  Eigen::Isometry3d box_pose = Eigen::Isometry3d::Identity();  // box centre and axes
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();          // full edge lengths
  double fit_residual_m = 0;           // mean distance of the visible points to the box surface
  std::string method;                  // "box" or "extrusion"
  double floor_z = 0;                  // support plane height found by RANSAC
  int clusters = 0;                    // clusters found in the bin
};

// Thrown for clouds that cannot be processed: empty, all NaN/Inf, too large, no
// object in the bin. The message names the problem.
class PerceptionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

ObjectEstimate estimate_object(std::span<const float> xyz, const PerceptionParams& params = {});

// Box fit alone, for points of one object on a floor at `floor_z`.
ObjectEstimate fit_box(const std::vector<float>& xyz, double floor_z, const PerceptionParams& params = {});

// Points over the surface of a box, spaced about `spacing` apart; with `normals`,
// also each point's outward face normal (same layout).
std::vector<float> sample_box_surface(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size, double spacing,
                                      std::vector<float>* normals = nullptr);

// Distance of p to the surface of the box (negative inside).
double box_surface_distance(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size, const Eigen::Vector3d& p);

}  // namespace exg::perception
