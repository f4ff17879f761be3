#include "components/reposer_learned/observation.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include <mujoco/mujoco.h>

#include "components/reposing/goal_flow.hpp"
#include "planners/scene_facts.hpp"

namespace exg::reposer_learned {

namespace {

// A box's face: its centre, outward normal and the two half-edges spanning it.
struct Face {
  Eigen::Vector3d center, normal, u, v;
  double area() const { return 4 * u.norm() * v.norm(); }
};

std::vector<Face> faces_of(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half) {
  std::vector<Face> faces;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    for (const double sign : {1.0, -1.0}) {
      const Eigen::Vector3d n = sign * pose.linear().col(axis);
      faces.push_back({pose.translation() + half[axis] * n, n, half[a] * pose.linear().col(a),
                       half[b] * pose.linear().col(b)});
    }
  }
  return faces;
}

bool inside_box(const planners::StaticGeom& g, const Eigen::Vector3d& p, double tolerance) {
  const Eigen::Vector3d local = g.pose.inverse() * p;
  for (int i = 0; i < 3; ++i)
    if (std::abs(local[i]) > g.size[i] + tolerance) return false;
  return true;
}

// `count` indices into [0, n): all of them in random order while there are enough,
// then again from the start.
std::vector<std::size_t> draw(std::size_t n, int count, std::mt19937_64& rng) {
  std::vector<std::size_t> all(n), out;
  std::iota(all.begin(), all.end(), 0);
  std::shuffle(all.begin(), all.end(), rng);
  for (int i = 0; i < count; ++i) out.push_back(all[static_cast<std::size_t>(i) % n]);
  return out;
}

}  // namespace

ScenePoints sample_scene_points(const std::vector<planners::StaticGeom>& statics, const SceneSampling& s) {
  const planners::BinInside bin = planners::scene_facts(statics).bin;
  const Eigen::Vector2d centre(bin.center_x, bin.center_y);
  ScenePoints out;
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (const auto& g : statics) {
    if (g.type != mjGEOM_BOX) continue;
    for (const Face& f : faces_of(g.pose, Eigen::Vector3d(g.size[0], g.size[1], g.size[2]))) {
      const auto count = static_cast<int>(f.area() * s.density);
      for (int i = 0; i < count; ++i) {
        const Eigen::Vector3d p = f.center + unit(rng) * f.u + unit(rng) * f.v;
        if (((p.head<2>() - centre).array().abs() > s.half.array()).any()) continue;
        const bool buried = std::any_of(statics.begin(), statics.end(), [&](const planners::StaticGeom& other) {
          return &other != &g && other.type == mjGEOM_BOX && inside_box(other, p, 1e-4);
        });
        if (buried) continue;
        out.points.push_back(p);
        out.normals.push_back(f.normal);
      }
    }
  }
  return out;
}

void box_surface(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size, int count, std::mt19937_64& rng,
                 std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d>& normals) {
  const std::vector<Face> faces = faces_of(pose, size / 2);
  std::vector<double> areas;
  for (const auto& f : faces) areas.push_back(f.area());
  std::discrete_distribution<int> pick(areas.begin(), areas.end());
  std::uniform_real_distribution<double> unit(-1, 1);
  points.clear();
  normals.clear();
  for (int i = 0; i < count; ++i) {
    const Face& f = faces[static_cast<std::size_t>(pick(rng))];
    points.push_back(f.center + unit(rng) * f.u + unit(rng) * f.v);
    normals.push_back(f.normal);
  }
}

Observation make_observation(const std::vector<Eigen::Vector3d>& surface, const std::vector<Eigen::Vector3d>& normals,
                             const Eigen::Isometry3d& pose, const Eigen::Isometry3d& goal, const ScenePoints& scene,
                             const ObservationParams& params, std::mt19937_64& rng) {
  if (surface.empty()) throw std::invalid_argument("the object has no surface points");
  if (normals.size() != surface.size())
    throw std::invalid_argument("the object has " + std::to_string(surface.size()) + " points but " +
                                std::to_string(normals.size()) + " normals");
  if (params.object_points < 1 || params.background_points < 0)
    throw std::invalid_argument("an observation needs at least one object point");
  Observation obs;
  obs.object_points = params.object_points;
  const Eigen::Vector3d center = pose.translation();
  auto add = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n, float mask, const Eigen::Vector3d& flow) {
    const Eigen::Vector3d rel = p - center;
    obs.features.insert(obs.features.end(), {float(rel.x()), float(rel.y()), float(rel.z()), float(n.x()),
                                             float(n.y()), float(n.z()), mask, float(flow.x()), float(flow.y()),
                                             float(flow.z())});
  };

  reposing::ObjectPoints local;
  for (const std::size_t i : draw(surface.size(), params.object_points, rng)) {
    obs.contacts.push_back(surface[i]);
    obs.normals.push_back(normals[i]);
    local.local.push_back(pose.inverse() * surface[i]);
  }
  const Eigen::Isometry3d target = reposing::nearest_goal(local, pose, reposing::goal_at(goal, pose));
  double flow_sum = 0;
  for (std::size_t i = 0; i < local.local.size(); ++i) {
    const Eigen::Vector3d flow = target * local.local[i] - obs.contacts[i];
    flow_sum += flow.norm();
    add(obs.contacts[i], obs.normals[i], 1.0f, flow);
  }
  obs.goal_flow = flow_sum / static_cast<double>(local.local.size());

  if (params.background_points == 0 || scene.points.empty()) return obs;
  // The scene points near the object; the nearest ones where too few are.
  std::vector<std::size_t> near;
  const double r2 = params.background_radius_m * params.background_radius_m;
  for (std::size_t i = 0; i < scene.points.size(); ++i)
    if ((scene.points[i] - center).head<2>().squaredNorm() <= r2) near.push_back(i);
  if (near.size() < static_cast<std::size_t>(params.background_points)) {
    near.resize(scene.points.size());
    std::iota(near.begin(), near.end(), 0);
    const auto k = std::min(near.size(), static_cast<std::size_t>(params.background_points));
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end(),
                      [&](std::size_t a, std::size_t b) {
                        return (scene.points[a] - center).squaredNorm() < (scene.points[b] - center).squaredNorm();
                      });
    near.resize(k);
  }
  for (const std::size_t j : draw(near.size(), params.background_points, rng))
    add(scene.points[near[j]], scene.normals[near[j]], 0.0f, Eigen::Vector3d::Zero());
  return obs;
}

}  // namespace exg::reposer_learned
