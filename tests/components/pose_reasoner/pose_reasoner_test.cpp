#include "components/pose_reasoner/pose_reasoner.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace exg::pose_reasoner {
namespace {

TEST(PoseReasoner, PicksASideStandingPoseForAFlatBox) {
  planners::RobotModel robot(EXG_SOURCE_DIR "/models/panda.xml");
  planners::CollisionWorld world(EXG_SOURCE_DIR "/models/scene.xml");
  grasping::HandModel hand(robot);
  Eigen::Isometry3d box = Eigen::Isometry3d::Identity();
  box.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  box.translation() = Eigen::Vector3d(0.5, 0.05, 0.01 + 0.025);
  const Eigen::Vector3d size(0.18, 0.12, 0.05);
  const auto t0 = std::chrono::steady_clock::now();
  const auto d = reason_goal(box, size, robot, world, hand);
  std::printf("pose reasoning: %.0f ms, %zu candidates\n",
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(), d.candidates.size());
  ASSERT_TRUE(d.found);
  // Standing on a side: the box's 5 cm edge is horizontal now, between the fingers.
  const Eigen::Vector3d thin_axis = d.goal.pose.linear().col(2);
  EXPECT_LT(std::abs(thin_axis.z()), 0.1) << "face " << d.goal.face;
  EXPECT_NEAR(d.goal.rotation_rad, M_PI / 2, 0.6);
  EXPECT_GT(d.goal.grasps, 0);
  // The pose it is in now has no grasp, and says why.
  bool current_rejected = false;
  for (const auto& c : d.candidates)
    if (c.face == "-z" && c.rotation_rad < 0.01) current_rejected = !c.rejected.empty() && c.grasps == 0;
  EXPECT_TRUE(current_rejected);
}

}  // namespace
}  // namespace exg::pose_reasoner
