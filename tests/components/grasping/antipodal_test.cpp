// The 6-DoF antipodal sampler: grasps on a standing box, none through the table.
#include <gtest/gtest.h>

#include <cmath>

#include "components/grasping/antipodal.hpp"
#include "components/perception/perception.hpp"

namespace exg::grasping {
namespace {

struct Scene {
  planners::RobotModel robot{EXG_SOURCE_DIR "/models/panda.xml"};
  planners::CollisionWorld world{EXG_SOURCE_DIR "/models/scene.xml"};
  HandModel hand{robot};
};

std::vector<Grasp6D> grasps_on(Scene& s, const Eigen::Vector3d& centre, const Eigen::Vector3d& size, double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = centre;
  std::vector<float> normals;
  const auto xyz = perception::sample_box_surface(pose, size, 0.005, &normals);
  s.world.set_object({pose, size});
  return sample_antipodal_grasps(xyz, normals, s.hand, s.world);
}

TEST(Antipodal, FindsCollisionFreeGraspsOnAStandingBox) {
  Scene s;
  const auto grasps = grasps_on(s, {0.5, 0.0, 0.06}, {0.12, 0.04, 0.10}, 0.4);
  ASSERT_FALSE(grasps.empty());
  const auto& best = grasps.front();
  EXPECT_NEAR(best.width, 0.04, 0.006);
  EXPECT_GT(best.approach, 0.9) << "from above";
  EXPECT_GE(best.antipodality, std::cos(std::atan(0.5)));
  for (const auto& g : grasps) {
    const auto c = s.world.check_shapes(s.hand.at(g.tcp, std::min(0.08, g.width + 0.02)), true);
    EXPECT_FALSE(c.collides) << c.what;
  }
}

TEST(Antipodal, NeverGraspsThroughTheTable) {
  Scene s;
  // Flat and wider than the stroke: only its 5 cm height fits, and a hand closing
  // vertically would have to reach under the box.
  EXPECT_TRUE(grasps_on(s, {0.5, 0.0, 0.035}, {0.15, 0.12, 0.05}, 0.2).empty());
  for (const auto& g : grasps_on(s, {0.45, 0.1, 0.045}, {0.07, 0.2, 0.07}, 0.0)) {
    for (const auto& shape : s.hand.at(g.tcp, std::min(0.08, g.width + 0.02)))
      EXPECT_GT(shape.pose.translation().z(), 0.0) << shape.name;
    EXPECT_FALSE(s.world.check_shapes(s.hand.at(g.tcp, std::min(0.08, g.width + 0.02)), false).collides);
  }
}

// Contact pairs found once in the box's own frame are the pairs found on the points
// at any pose, moved there; the grasps made from them at that pose are as good as those
// sampled there (the pose reasoner relies on both).
TEST(Antipodal, PairsInTheBoxFrameGiveTheGraspsAtAnyPose) {
  Scene s;
  const Eigen::Vector3d size(0.12, 0.04, 0.10);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.5, -0.05, 0.06);
  std::vector<float> body_normals, world_normals;
  const auto body = perception::sample_box_surface(Eigen::Isometry3d::Identity(), size, 0.005, &body_normals);
  const auto world = perception::sample_box_surface(pose, size, 0.005, &world_normals);
  const auto in_body = antipodal_contacts(body, body_normals);
  const auto in_world = antipodal_contacts(world, world_normals);
  ASSERT_FALSE(in_body.pairs.empty());
  ASSERT_EQ(in_body.pairs.size(), in_world.pairs.size());
  for (std::size_t i = 0; i < in_body.pairs.size(); ++i) {
    EXPECT_LT((pose * in_body.pairs[i].first - in_world.pairs[i].first).norm(), 1e-5) << i;
    EXPECT_LT((pose * in_body.pairs[i].second - in_world.pairs[i].second).norm(), 1e-5) << i;
  }
  s.world.set_object({pose, size});
  const auto at_pose = grasps_at(in_body, pose, s.hand, s.world);
  const auto sampled = sample_antipodal_grasps(world, world_normals, s.hand, s.world);
  ASSERT_FALSE(at_pose.empty());
  EXPECT_NEAR(at_pose.front().score, sampled.front().score, 0.02);
  EXPECT_NEAR(static_cast<double>(at_pose.size()), static_cast<double>(sampled.size()), 0.1 * sampled.size());
  for (const auto& g : at_pose)
    EXPECT_FALSE(s.world.check_shapes(s.hand.at(g.tcp, std::min(0.08, g.width + 0.02)), true).collides);
}

// Asking for the best few checks collisions only until they are found: the same
// grasps as the head of the full list.
TEST(Antipodal, MaxGraspsKeepsTheBestOnes) {
  Scene s;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.06);
  const Eigen::Vector3d size(0.12, 0.04, 0.10);
  std::vector<float> normals;
  const auto xyz = perception::sample_box_surface(pose, size, 0.005, &normals);
  s.world.set_object({pose, size});
  const auto all = sample_antipodal_grasps(xyz, normals, s.hand, s.world);
  AntipodalParams p;
  p.max_grasps = 5;
  const auto few = sample_antipodal_grasps(xyz, normals, s.hand, s.world, p);
  ASSERT_GT(all.size(), 5u);
  ASSERT_EQ(few.size(), 5u);
  for (std::size_t i = 0; i < few.size(); ++i) EXPECT_EQ(few[i].score, all[i].score) << i;
}

// reposer_mpc's model hand carries the wrist: wherever the arm is, wrist_at(the TCP)
// puts link7's shapes where the robot has them, above the hand.
TEST(HandModel, TheWristRidesWithTheTcpWhereverTheArmIs) {
  Scene s;
  const planners::Joints q{0.3, 0.2, -0.1, -2.1, 0.2, 2.3, 0.1};
  s.robot.set(q);
  const Eigen::Isometry3d tcp = s.robot.tcp();
  const auto wrist = s.hand.wrist_at(tcp);
  ASSERT_EQ(wrist.size(), 1u);
  EXPECT_EQ(wrist[0].name, "link7_col");
  s.robot.set(q);  // wrist_at poses the robot at home to measure
  for (const auto& g : s.robot.collision_geoms()) {
    if (g.name != wrist[0].name) continue;
    EXPECT_LT((s.robot.geom_pose(g.geom).translation() - wrist[0].pose.translation()).norm(), 1e-9);
    EXPECT_LT((s.robot.geom_pose(g.geom).linear() - wrist[0].pose.linear()).norm(), 1e-9);
  }
  // Above the fingers: 0.13-0.23 m up the hand's axis from the TCP.
  const double up = (tcp.inverse() * wrist[0].pose).translation().z();
  EXPECT_LT(up, -0.12) << "the TCP's z points out of the fingers";
}

}  // namespace
}  // namespace exg::grasping
