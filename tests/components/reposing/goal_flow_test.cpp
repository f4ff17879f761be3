#include "components/reposing/goal_flow.hpp"

#include <gtest/gtest.h>

namespace exg::reposing {
namespace {

// Points on the surface of a 0.2 x 0.1 x 0.04 box at `pose` (its eight corners).
std::vector<float> corners(const Eigen::Isometry3d& pose) {
  std::vector<float> xyz;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p = pose * Eigen::Vector3d((i & 1 ? 0.1 : -0.1), (i & 2 ? 0.05 : -0.05), (i & 4 ? 0.02 : -0.02));
    xyz.insert(xyz.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  }
  return xyz;
}

TEST(GoalFlow, IsTheMeanPointDistance) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.5, 0, 0.03);
  const ObjectPoints pts = object_points(corners(pose), pose);
  ASSERT_EQ(pts.local.size(), 8u);
  EXPECT_NEAR(goal_flow(pts, pose, pose), 0.0, 1e-6);
  Eigen::Isometry3d moved = pose;
  moved.translation().x() += 0.07;
  EXPECT_NEAR(goal_flow(pts, pose, moved), 0.07, 1e-6);
  // A quarter turn about the long axis moves every corner.
  Eigen::Isometry3d tipped = pose * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  EXPECT_GT(goal_flow(pts, pose, tipped), 0.03);
  EXPECT_EQ(goal_flow(ObjectPoints{}, pose, moved), 0.0);
}

TEST(GoalFlow, TheBoxsHalfTurnsAreTheSamePose) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const ObjectPoints pts = object_points(corners(pose), pose);
  for (const Eigen::Vector3d axis : {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()})
    EXPECT_NEAR(goal_flow(pts, pose, pose * Eigen::AngleAxisd(M_PI, axis)), 0.0, 1e-6);
}

TEST(GoalFlow, AlignAxesRestoresTheFirstFitsOrder) {
  const Eigen::Vector3d reference(0.2, 0.1, 0.04);
  // The same box fitted with its axes in another order: y, z, x.
  Eigen::Isometry3d fitted = Eigen::Isometry3d::Identity();
  fitted.linear().col(0) = Eigen::Vector3d::UnitY();
  fitted.linear().col(1) = Eigen::Vector3d::UnitZ();
  fitted.linear().col(2) = Eigen::Vector3d::UnitX();
  Eigen::Vector3d size;
  const Eigen::Isometry3d aligned = align_axes(fitted, Eigen::Vector3d(0.1, 0.04, 0.2), reference, &size);
  EXPECT_TRUE(size.isApprox(reference));
  EXPECT_NEAR(aligned.linear().determinant(), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(aligned.linear().col(0).dot(Eigen::Vector3d::UnitX())), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(aligned.linear().col(2).dot(Eigen::Vector3d::UnitZ())), 1.0, 1e-9);
}

}  // namespace
}  // namespace exg::reposing
