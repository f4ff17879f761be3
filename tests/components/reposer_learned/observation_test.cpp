#include "components/reposer_learned/observation.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace exg::reposer_learned {
namespace {

const std::string kScene = EXG_SOURCE_DIR "/models/scene.xml";

Eigen::Isometry3d lying(double x, double y, double yaw) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, 0.01 + 0.025);
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

struct Fixture : ::testing::Test {
  ScenePoints scene = sample_scene_points(planners::load_scene_statics(kScene));
  Eigen::Vector3d size{0.15, 0.12, 0.05};
};

TEST_F(Fixture, ScenePointsLieOnExposedFacesOfTheBinAndTable) {
  ASSERT_GT(scene.points.size(), 1000u);
  for (std::size_t i = 0; i < scene.points.size(); ++i) {
    const auto& p = scene.points[i];
    ASSERT_NEAR(scene.normals[i].norm(), 1.0, 1e-9);
    // Nothing buried: no point inside the bin's floor (0 < z < 0.01 within its walls).
    const bool in_floor = std::abs(p.x() - 0.5) < 0.22 && std::abs(p.y()) < 0.26 && p.z() > 1e-3 && p.z() < 0.009;
    ASSERT_FALSE(in_floor) << p.transpose();
    ASSERT_GT(p.z(), -0.041);
  }
}

TEST_F(Fixture, AnObservationHasTheObjectFirstThenItsSurroundings) {
  std::mt19937_64 rng(1);
  std::vector<Eigen::Vector3d> pts, normals;
  const Eigen::Isometry3d pose = lying(0.5, 0.05, 0.3);
  box_surface(pose, size, 1000, rng, pts, normals);
  ObservationParams params;
  const Observation obs = make_observation(pts, normals, pose, pose, scene, params, rng);
  ASSERT_EQ(obs.points(), params.object_points + params.background_points);
  ASSERT_EQ(obs.object_points, params.object_points);
  ASSERT_EQ(obs.contacts.size(), static_cast<std::size_t>(params.object_points));
  for (int i = 0; i < obs.points(); ++i) {
    const float* f = &obs.features[static_cast<std::size_t>(i * kFeatures)];
    const bool object = i < params.object_points;
    EXPECT_EQ(f[kMaskFeature], object ? 1.0f : 0.0f);
    const Eigen::Vector3d rel(f[0], f[1], f[2]);
    if (object) EXPECT_LT(rel.norm(), size.norm() / 2 + 1e-6);
    else EXPECT_LT(rel.head<2>().norm(), params.background_radius_m + 1e-6);
  }
  // At its goal already: no flow anywhere.
  EXPECT_NEAR(obs.goal_flow, 0, 1e-6);
}

TEST_F(Fixture, GoalFlowPointsToTheGoalPoseAndIgnoresWhereOnTheFloor) {
  std::mt19937_64 rng(2);
  std::vector<Eigen::Vector3d> pts, normals;
  const Eigen::Isometry3d pose = lying(0.45, -0.05, 0.0);
  box_surface(pose, size, 500, rng, pts, normals);
  // Elsewhere on the floor, the same orientation: as good as the goal.
  EXPECT_NEAR(make_observation(pts, normals, pose, lying(0.6, 0.1, 0.0), scene, {}, rng).goal_flow, 0, 1e-6);
  // Standing on its side: the goal turns the box a quarter about x.
  Eigen::Isometry3d goal = pose;
  goal.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  goal.translation().z() = 0.01 + size.y() / 2;
  const Observation obs = make_observation(pts, normals, pose, goal, scene, {}, rng);
  EXPECT_GT(obs.goal_flow, 0.02);
  // Each object point's flow is its position under the goal minus its own.
  for (int i = 0; i < obs.object_points; ++i) {
    const float* f = &obs.features[static_cast<std::size_t>(i * kFeatures)];
    const Eigen::Vector3d flow(f[kFlowFeature], f[kFlowFeature + 1], f[kFlowFeature + 2]);
    const Eigen::Vector3d p = obs.contacts[static_cast<std::size_t>(i)];
    const Eigen::Vector3d moved = p + flow;
    // The moved point lies on the box at the goal (up to the box's symmetries).
    const Eigen::Vector3d local = (goal.inverse() * moved).cwiseAbs();
    EXPECT_NEAR((local.array() / (size / 2).array()).maxCoeff(), 1.0, 1e-4) << i;
  }
}

TEST_F(Fixture, BadSurfacesAreErrors) {
  std::mt19937_64 rng(3);
  const Eigen::Isometry3d pose = lying(0.5, 0, 0);
  EXPECT_THROW(make_observation({}, {}, pose, pose, scene, {}, rng), std::invalid_argument);
  EXPECT_THROW(make_observation({Eigen::Vector3d(0.5, 0, 0.05)}, {}, pose, pose, scene, {}, rng), std::invalid_argument);
}

}  // namespace
}  // namespace exg::reposer_learned
