// The planar baseline: no grasp on flat boxes wider than the stroke, grasps on a
// box standing on its side; on synthetic and on rendered, perceived clouds.
#include <gtest/gtest.h>

#include <cmath>

#include "components/grasping/planar.hpp"
#include "components/perception/perception.hpp"
#include "components/sim/cloud.hpp"
#include "components/sim/world.hpp"
#include "tests/support/box_points.hpp"

namespace exg::grasping {
namespace {

using exg::testing::box_faces;

TEST(Planar, NoGraspOnAFlatBoxWiderThanTheStroke) {
  std::vector<float> xyz, normals;
  box_faces({0.5, 0, 0.035}, {0.15, 0.12, 0.05}, xyz, normals);
  EXPECT_TRUE(detect_planar_grasps(xyz, normals, 0.01).empty());
}

TEST(Planar, GraspsABoxStandingOnItsSide) {
  std::vector<float> xyz, normals;
  box_faces({0.5, 0, 0.06}, {0.12, 0.04, 0.10}, xyz, normals);
  const auto grasps = detect_planar_grasps(xyz, normals, 0.01);
  ASSERT_FALSE(grasps.empty());
  EXPECT_NEAR(grasps.front().width, 0.04, 0.005);
  EXPECT_NEAR(std::abs(std::sin(grasps.front().angle)), 1.0, 0.1) << "closes across the 4 cm side (y)";
  EXPECT_GT(grasps.front().centre.z(), 0.01 + 0.004 - 1e-9) << "fingertips clear the table";
  EXPECT_THROW(detect_planar_grasps(xyz, {}, 0.01), std::invalid_argument);
}

TEST(Planar, NoGraspOnRenderedFlatBoxes) {
  sim::World world(EXG_SOURCE_DIR "/models/scene.xml");
  sim::DepthCameras cams(world.model(), 640, 480);
  for (uint64_t seed = 0; seed < 12; ++seed) {
    world.reset(sim::sample_episode(seed));
    const auto obj = perception::estimate_object(sim::fuse_cloud(cams.render(world.data()), {}).xyz);
    EXPECT_TRUE(detect_planar_grasps(obj.visible, obj.visible_normals, obj.floor_z).empty()) << "seed " << seed;
  }
  // The same scene with the box stood on its side is graspable.
  sim::EpisodeSpec e = sim::sample_episode(3);
  e.size[0] = 0.14, e.size[1] = 0.05, e.size[2] = 0.12, e.yaw = 0.3;
  e.position[0] = 0.5, e.position[1] = 0.0, e.position[2] = 0.01 + 0.06 + 0.001;
  world.reset(e);
  const auto obj = perception::estimate_object(sim::fuse_cloud(cams.render(world.data()), {}).xyz);
  const auto grasps = detect_planar_grasps(obj.visible, obj.visible_normals, obj.floor_z);
  ASSERT_FALSE(grasps.empty());
  EXPECT_NEAR(grasps.front().width, 0.05, 0.008);
}

}  // namespace
}  // namespace exg::grasping
