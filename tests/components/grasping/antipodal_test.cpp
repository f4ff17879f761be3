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

}  // namespace
}  // namespace exg::grasping
