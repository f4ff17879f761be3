#include "components/perception/perception.hpp"

#include <algorithm>
#include <cmath>

#include <pcl/console/print.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

namespace exg::perception {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Eigen::Vector3d at(const Cloud& c, std::size_t i) { return c[i].getVector3fMap().cast<double>(); }

// RANSAC plane through `cloud` with its normal along `axis` (within 10 degrees).
// Returns the inliers and sets `normal` and `offset` (normal . p = offset).
std::vector<int> plane_along(const Cloud::Ptr& cloud, const Eigen::Vector3f& axis, bool normal_parallel,
                             double threshold, Eigen::Vector3d& normal, double& offset) {
  if (cloud->size() < 10) return {};
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(normal_parallel ? pcl::SACMODEL_PERPENDICULAR_PLANE : pcl::SACMODEL_PARALLEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setAxis(axis);
  seg.setEpsAngle(10.0 * M_PI / 180.0);
  seg.setDistanceThreshold(threshold);
  seg.setMaxIterations(300);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coeff;
  seg.segment(inliers, coeff);
  if (inliers.indices.empty() || coeff.values.size() < 4) return {};
  normal = Eigen::Vector3d(coeff.values[0], coeff.values[1], coeff.values[2]);
  const double n = normal.norm();
  normal /= n;
  offset = -coeff.values[3] / n;
  return inliers.indices;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * (v.size() - 1))];
}

// Yaw about `up` of the smallest-area rectangle around the points' projections.
Eigen::Vector3d min_area_axis(const Cloud& c, const Eigen::Vector3d& up) {
  Eigen::Vector3d u = up.unitOrthogonal(), v = up.cross(u);
  double best_area = 1e18;
  Eigen::Vector3d best = u;
  for (int deg = 0; deg < 90; ++deg) {
    const double a = deg * M_PI / 180.0;
    const Eigen::Vector3d e1 = std::cos(a) * u + std::sin(a) * v, e2 = up.cross(e1);
    double lo1 = 1e9, hi1 = -1e9, lo2 = 1e9, hi2 = -1e9;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Eigen::Vector3d p = at(c, i);
      lo1 = std::min(lo1, p.dot(e1)), hi1 = std::max(hi1, p.dot(e1));
      lo2 = std::min(lo2, p.dot(e2)), hi2 = std::max(hi2, p.dot(e2));
    }
    const double area = (hi1 - lo1) * (hi2 - lo2);
    if (area < best_area) best_area = area, best = e1;
  }
  return best;
}

Cloud::Ptr to_cloud(const std::vector<float>& xyz) {
  auto c = pcl::make_shared<Cloud>();
  c->reserve(xyz.size() / 3);
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) c->push_back(pcl::PointXYZ(xyz[i], xyz[i + 1], xyz[i + 2]));
  return c;
}

std::vector<float> to_xyz(const Cloud& c) {
  std::vector<float> out;
  out.reserve(3 * c.size());
  for (const auto& p : c) out.insert(out.end(), {p.x, p.y, p.z});
  return out;
}

// A threshold tuned for perfect depth, widened to k sigma of the sensor's noise.
double widened(double nominal, double k, const PerceptionParams& p) { return std::max(nominal, k * p.depth_sigma_m); }

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

double depth_sigma_at_bin(double axial_noise_at_1m_m, const std::vector<Eigen::Vector3d>& camera_origins,
                          const planners::BinInside& bin) {
  const Eigen::Vector3d centre(bin.center_x, bin.center_y, bin.floor_z);
  double farthest = 0;
  for (const auto& o : camera_origins) farthest = std::max(farthest, (o - centre).norm());
  return axial_noise_at_1m_m * farthest * farthest;
}

double box_surface_distance(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = (pose.inverse() * p).cwiseAbs() - size / 2;
  const double outside = q.cwiseMax(0.0).norm();
  return outside > 0 ? outside : q.maxCoeff();
}

std::vector<float> sample_box_surface(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size, double spacing,
                                      std::vector<float>* normals) {
  std::vector<float> out;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const int na = std::max(1, static_cast<int>(std::ceil(size[a] / spacing)));
    const int nb = std::max(1, static_cast<int>(std::ceil(size[b] / spacing)));
    for (const double side : {-0.5, 0.5}) {
      for (int i = 0; i <= na; ++i) {
        for (int j = 0; j <= nb; ++j) {
          Eigen::Vector3d local;
          local[axis] = side * size[axis];
          local[a] = (static_cast<double>(i) / na - 0.5) * size[a];
          local[b] = (static_cast<double>(j) / nb - 0.5) * size[b];
          const Eigen::Vector3d w = pose * local;
          out.insert(out.end(), {static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z())});
          if (normals) {
            const Eigen::Vector3d n = pose.linear().col(axis) * (side > 0 ? 1.0 : -1.0);
            normals->insert(normals->end(), {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())});
          }
        }
      }
    }
  }
  return out;
}

ObjectEstimate fit_box(const std::vector<float>& xyz, double floor_z, const PerceptionParams& params) {
  ObjectEstimate est;
  est.floor_z = floor_z;
  const Cloud::Ptr cloud = to_cloud(xyz);
  if (cloud->size() < 10) throw PerceptionError("too few object points to fit a box (" + std::to_string(cloud->size()) + ")");
  est.visible = xyz;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < cloud->size(); ++i) centroid += at(*cloud, i);
  centroid /= static_cast<double>(cloud->size());

  // Normals, turned outward from the centroid (the objects are convex).
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  ne.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ne.setRadiusSearch(params.normal_radius_m);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  est.visible_normals.reserve(xyz.size());
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    Eigen::Vector3d n = normals[i].getNormalVector3fMap().cast<double>();
    if (!n.allFinite() || n.norm() < 1e-6) n = (at(*cloud, i) - centroid).normalized();
    if (n.dot(at(*cloud, i) - centroid) < 0) n = -n;
    est.visible_normals.insert(est.visible_normals.end(),
                               {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())});
  }

  // Axes: the largest face's normal, then a face at right angles to it (or the
  // smallest rectangle around the points seen along the first axis).
  Eigen::Vector3d n1 = Eigen::Vector3d::UnitZ(), n2;
  double off = 0;
  {
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(widened(0.004, 2.5, params));
    seg.setMaxIterations(300);
    seg.setInputCloud(cloud);
    pcl::PointIndices inl;
    pcl::ModelCoefficients co;
    seg.segment(inl, co);
    if (inl.indices.size() >= 20) {
      n1 = Eigen::Vector3d(co.values[0], co.values[1], co.values[2]).normalized();
      auto rest = pcl::make_shared<Cloud>();
      std::vector<bool> used(cloud->size(), false);
      for (int i : inl.indices) used[i] = true;
      for (std::size_t i = 0; i < cloud->size(); ++i)
        if (!used[i]) rest->push_back((*cloud)[i]);
      Eigen::Vector3d m;
      const auto side = plane_along(rest, n1.cast<float>(), false, widened(0.004, 2.5, params), m, off);
      if (side.size() >= 20) n2 = (m - m.dot(n1) * n1).normalized();
      else n2 = min_area_axis(*cloud, n1);
    } else {
      n2 = min_area_axis(*cloud, n1);
    }
  }
  const Eigen::Vector3d n3 = n1.cross(n2).normalized();
  n2 = n3.cross(n1).normalized();
  Eigen::Matrix3d R;
  R.col(0) = n1, R.col(1) = n2, R.col(2) = n3;

  // Extents, robust to a few stray points.
  Eigen::Vector3d lo, hi;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> t(cloud->size());
    for (std::size_t i = 0; i < cloud->size(); ++i) t[i] = at(*cloud, i).dot(R.col(k));
    lo[k] = percentile(t, 0.002);
    hi[k] = percentile(t, 0.998);
    if (params.depth_sigma_m > 0) {
      // Noise scatters a face's points to both sides of it, so the extremes lie
      // outside the box: a face that is seen lies at the median of its points
      // (those near the extreme whose normals point along the axis).
      const double band = widened(0.006, 4, params);
      for (const double sign : {-1.0, 1.0}) {
        double& extreme = sign > 0 ? hi[k] : lo[k];
        std::vector<double> face;
        for (std::size_t i = 0; i < cloud->size(); ++i) {
          const Eigen::Vector3d n(est.visible_normals[3 * i], est.visible_normals[3 * i + 1], est.visible_normals[3 * i + 2]);
          if (sign * n.dot(R.col(k)) > 0.9 && std::abs(t[i] - extreme) < band) face.push_back(t[i]);
        }
        if (face.size() >= 20) extreme = median(face);
      }
    }
  }
  // The bottom is never seen: the box reaches down to the support plane. Extend
  // along the axis closest to vertical until the lowest corner touches the floor.
  int down = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(R.col(k).z()) > std::abs(R.col(down).z())) down = k;
  double lowest = 1e9;
  for (int c = 0; c < 8; ++c) {
    Eigen::Vector3d local(c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]);
    lowest = std::min(lowest, (R * local).z());
  }
  if (lowest > floor_z) {
    const double dz = lowest - floor_z, az = R.col(down).z();
    if (az > 0) lo[down] -= dz / az;
    else hi[down] += dz / -az;
  }
  est.box_size = hi - lo;
  est.box_pose.linear() = R;
  est.box_pose.translation() = R * ((lo + hi) / 2);
  double residual = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i)
    residual += std::abs(box_surface_distance(est.box_pose, est.box_size, at(*cloud, i)));
  est.fit_residual_m = residual / static_cast<double>(cloud->size());
  est.method = "box";
  if (est.fit_residual_m <= params.box_residual_limit_m) {
    est.completed = sample_box_surface(est.box_pose, est.box_size, params.completion_spacing_m, &est.completed_normals);
  } else {
    // Not a box: extrude what is seen straight down to the support plane.
    est.method = "extrusion";
    est.completed = xyz;
    est.completed_normals = est.visible_normals;
    for (std::size_t i = 0; i < cloud->size(); ++i) {
      const auto& p = (*cloud)[i];
      for (double z = p.z - params.completion_spacing_m; z > floor_z; z -= params.completion_spacing_m) {
        est.completed.insert(est.completed.end(), {p.x, p.y, static_cast<float>(z)});
        est.completed_normals.insert(est.completed_normals.end(), est.visible_normals.begin() + 3 * i,
                                     est.visible_normals.begin() + 3 * i + 3);
      }
    }
  }
  return est;
}

ObjectEstimate estimate_object(std::span<const float> xyz, const PerceptionParams& p) {
  // RANSAC's "sample points too similar" chatter is expected on small faces.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  if (xyz.empty()) throw PerceptionError("the cloud is empty");
  if (xyz.size() % 3 != 0) throw PerceptionError("the cloud has " + std::to_string(xyz.size()) + " values, not a multiple of 3");
  if (xyz.size() / 3 > p.max_points)
    throw PerceptionError("the cloud has " + std::to_string(xyz.size() / 3) + " points, more than the limit of " +
                          std::to_string(p.max_points));
  const planners::BinInside& b = p.bin;
  auto inside = pcl::make_shared<Cloud>();
  std::size_t finite = 0;
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) {
    const float x = xyz[i], y = xyz[i + 1], z = xyz[i + 2];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;
    ++finite;
    // Just inside the walls: their outer faces and tops are not the bin's inside.
    if (std::abs(x - b.center_x) > b.half_x + 0.004 || std::abs(y - b.center_y) > b.half_y + 0.004) continue;
    if (z < b.floor_z - 0.02 || z > b.floor_z + p.max_height_m) continue;
    inside->push_back(pcl::PointXYZ(x, y, z));
  }
  if (finite == 0) throw PerceptionError("all " + std::to_string(xyz.size() / 3) + " points are NaN or Inf");

  // Refine the floor and the four walls from their nominal places by RANSAC.
  double floor_z = b.floor_z;
  {
    auto near = pcl::make_shared<Cloud>();
    for (const auto& q : *inside)
      if (std::abs(q.z - b.floor_z) < widened(0.004, 4, p)) near->push_back(q);
    Eigen::Vector3d n;
    double off;
    if (plane_along(near, Eigen::Vector3f::UnitZ(), true, widened(0.0015, 1.5, p), n, off).size() > 100)
      floor_z = n.z() > 0 ? off : -off;
  }
  double wall[4] = {b.center_x + b.half_x, b.center_x - b.half_x, b.center_y + b.half_y,
                    b.center_y - b.half_y};
  for (int w = 0; w < 4; ++w) {
    const int axis = w < 2 ? 0 : 1;
    auto near = pcl::make_shared<Cloud>();
    for (const auto& q : *inside)
      if (std::abs((axis == 0 ? q.x : q.y) - wall[w]) < 0.01 && q.z > floor_z + 0.02) near->push_back(q);
    Eigen::Vector3d n;
    double off;
    const Eigen::Vector3f ax = axis == 0 ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
    if (plane_along(near, ax, true, widened(0.003, 2, p), n, off).size() > 100) wall[w] = n[axis] > 0 ? off : -off;
  }
  const double floor_margin = widened(p.floor_margin_m, 2.5, p), wall_margin = widened(p.wall_margin_m, 2.5, p);
  auto object_region = pcl::make_shared<Cloud>();
  for (const auto& q : *inside) {
    if (q.z < floor_z + floor_margin) continue;
    if (q.x > wall[0] - wall_margin || q.x < wall[1] + wall_margin) continue;
    if (q.y > wall[2] - wall_margin || q.y < wall[3] + wall_margin) continue;
    object_region->push_back(q);
  }
  if (object_region->size() < static_cast<std::size_t>(p.min_cluster_points))
    throw PerceptionError("no object in the bin (" + std::to_string(object_region->size()) + " points above the floor)");

  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(p.cluster_tolerance_m);
  ec.setMinClusterSize(p.min_cluster_points);
  ec.setMaxClusterSize(static_cast<int>(object_region->size()));
  ec.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ec.setInputCloud(object_region);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  if (clusters.empty()) throw PerceptionError("no object in the bin (no cluster of " + std::to_string(p.min_cluster_points) + " points)");
  const auto& largest = *std::max_element(clusters.begin(), clusters.end(), [](const auto& a, const auto& c) {
    return a.indices.size() < c.indices.size();
  });
  auto object = pcl::make_shared<Cloud>();
  for (int i : largest.indices) object->push_back((*object_region)[i]);
  if (p.depth_sigma_m > 0) {
    // Stray points (a frayed edge, a floor point the margin missed) would stretch the box.
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(object);
    sor.setMeanK(16);
    sor.setStddevMulThresh(2.0);
    auto kept = pcl::make_shared<Cloud>();
    sor.filter(*kept);
    if (kept->size() >= static_cast<std::size_t>(p.min_cluster_points)) object = kept;
  }
  ObjectEstimate est = fit_box(to_xyz(*object), floor_z, p);
  est.clusters = static_cast<int>(clusters.size());
  if (est.method == "box") {
    // The box's lowest few millimetres were cut with the floor: take back the points
    // there that lie on the fitted box rather than on the floor.
    for (const auto& q : *inside) {
      const double above = q.z - floor_z;
      if (above < 0 || above >= floor_margin) continue;
      const Eigen::Vector3d v(q.x, q.y, q.z);
      const double d = std::abs(box_surface_distance(est.box_pose, est.box_size, v));
      if (d >= widened(0.0015, 1.5, p) || d >= above) continue;
      const Eigen::Vector3d local = est.box_pose.inverse() * v;
      int k = 0;
      for (int j = 1; j < 3; ++j)
        if (std::abs(std::abs(local[j]) - est.box_size[j] / 2) < std::abs(std::abs(local[k]) - est.box_size[k] / 2)) k = j;
      const Eigen::Vector3d n = est.box_pose.linear().col(k) * (local[k] > 0 ? 1.0 : -1.0);
      est.visible.insert(est.visible.end(), {q.x, q.y, q.z});
      est.visible_normals.insert(est.visible_normals.end(),
                                 {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())});
    }
  }
  return est;
}

}  // namespace exg::perception
