// HACMan's observation of a re-posing step, as plain numbers: object points and
// background points, each with per-point features — position (relative to the
// object's centre), normal, an object mask, and goal flow (where the point would be
// under the goal pose, minus where it is). The same function builds it from
// perception's completed cloud at runtime and from the training environment's box.
// No DDS, no torch.
#pragma once
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "planners/scene_statics.hpp"

namespace exg::reposer_learned {

// Features per point, in this order.
constexpr int kPositionFeature = 0;  // x y z, m, relative to the object's centre (world axes)
constexpr int kNormalFeature = 3;    // outward unit normal
constexpr int kMaskFeature = 6;      // 1 on the object, 0 on the background
constexpr int kFlowFeature = 7;      // goal flow, m
constexpr int kFeatures = 10;

struct ObservationParams {
  int object_points = 400;
  int background_points = 400;
  double background_radius_m = 0.3;  // scene points this close to the object (in x y) are background
};

struct Observation {
  int points() const { return static_cast<int>(features.size() / kFeatures); }
  // points() × kFeatures, row-major; the object's points come first.
  std::vector<float> features;
  int object_points = 0;
  // The object's points and normals in the world: an action's contact is one of them.
  std::vector<Eigen::Vector3d> contacts, normals;
  double goal_flow = 0;  // mean of the object points' goal flow lengths, m
};

// Points over the static scene's surfaces (the bin's floor and walls, the table), in
// the world frame, drawn once; an observation takes those near the object.
struct ScenePoints {
  std::vector<Eigen::Vector3d> points, normals;
};
struct SceneSampling {
  double density = 40000;                              // points per square metre
  Eigen::Vector2d half = Eigen::Vector2d(0.4, 0.45);   // how far around the bin's centre to sample
  uint64_t seed = 7;
};
// Points over the faces of the scene's box geoms within the sampled region, but not
// those buried in another geom (a wall's foot in the floor); the same every time.
ScenePoints sample_scene_points(const std::vector<planners::StaticGeom>& statics, const SceneSampling& sampling = {});

// The observation of an object whose surface points are `surface` (world, with outward
// `normals`) and whose fitted box is at `pose`, against the goal pose `goal` (the
// box's symmetries count as the goal; the goal is taken where the object now lies, as
// any place on the floor in the goal's orientation is as graspable). Points are drawn
// with `rng` from those given.
// @throws std::invalid_argument when there are no surface points or the normals do not match.
Observation make_observation(const std::vector<Eigen::Vector3d>& surface, const std::vector<Eigen::Vector3d>& normals,
                             const Eigen::Isometry3d& pose, const Eigen::Isometry3d& goal, const ScenePoints& scene,
                             const ObservationParams& params, std::mt19937_64& rng);

// Surface points of a box of edge lengths `size` at `pose`, evenly spread over its
// faces by area, with their outward normals (the training environment's cheap cloud,
// in place of a rendered and completed one).
void box_surface(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size, int count, std::mt19937_64& rng,
                 std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d>& normals);

}  // namespace exg::reposer_learned
