// The planar baseline: no grasp on flat boxes wider than the stroke, grasps on a
// box standing on its side; on synthetic and on rendered, perceived clouds.
#include <gtest/gtest.h>

#include <cmath>

#include "components/grasping/planar.hpp"
#include "components/perception/perception.hpp"
#include "components/sim/cloud.hpp"
#include "components/sim/world.hpp"

namespace exg::grasping {
namespace {

// The visible faces (top and four sides) of an axis-aligned box on the floor.
void box_faces(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, std::vector<float>& xyz,
               std::vector<float>& normals) {
  const double step = 0.004;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sgn : {-1.0, 1.0}) {
      if (axis == 2 && sgn < 0) continue;  // bottom, on the floor
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      for (double u = -size[a] / 2; u <= size[a] / 2; u += step) {
        for (double v = -size[b] / 2; v <= size[b] / 2; v += step) {
          Eigen::Vector3d p = centre, nrm = Eigen::Vector3d::Zero();
          p[axis] += sgn * size[axis] / 2;
          p[a] += u;
          p[b] += v;
          nrm[axis] = sgn;
          xyz.insert(xyz.end(), {float(p.x()), float(p.y()), float(p.z())});
          normals.insert(normals.end(), {float(nrm.x()), float(nrm.y()), float(nrm.z())});
        }
      }
    }
  }
}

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
  sim::World world(EXG_SOURCE_DIR "/models/scene.xml", {});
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
