// The simulated world without DDS: episodes, determinism, control, cameras.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "components/perception/perception.hpp"
#include "components/sim/cloud.hpp"
#include "components/sim/commands.hpp"
#include "components/sim/world.hpp"

namespace exg::sim {
namespace {

const std::string kScene = std::string(EXG_SOURCE_DIR) + "/models/scene.xml";

// Distance from p to the surface of the true box `b` (negative inside).
double box_surface_distance(const BoxTruth& b, const float* p) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(b.position[0], b.position[1], b.position[2]);
  pose.linear() = Eigen::Quaterniond(b.quaternion[0], b.quaternion[1], b.quaternion[2], b.quaternion[3]).toRotationMatrix();
  return perception::box_surface_distance(pose, Eigen::Vector3d(b.size[0], b.size[1], b.size[2]),
                                          Eigen::Vector3d(p[0], p[1], p[2]));
}

TEST(Episode, SameSeedSameEpisodeAndWithinRanges) {
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const auto a = sample_episode(seed), b = sample_episode(seed);
    EXPECT_EQ(std::memcmp(a.size, b.size, sizeof a.size), 0);
    EXPECT_EQ(a.yaw, b.yaw);
    EXPECT_EQ(a.placement, b.placement);
    EXPECT_GT(a.size[0], 0.08) << "wider than the stroke";
    EXPECT_GT(a.size[1], 0.08);
    EXPECT_LE(a.size[2], 0.07);
    EXPECT_GE(a.density, 50);
    EXPECT_LE(a.friction, 0.8);
  }
  int at_wall = 0;
  for (uint64_t seed = 0; seed < 200; ++seed) at_wall += sample_episode(seed).placement != "open";
  EXPECT_GT(at_wall, 60);
  EXPECT_LT(at_wall, 140);
  EpisodeRanges bad;
  bad.density = {2, 1};
  EXPECT_THROW(sample_episode(1, bad), std::invalid_argument);
}

// The variation files set the ranges they name and leave the rest the sim's defaults;
// every one of them gives episodes the sampler can place in the bin.
TEST(Episode, VariationFilesSetTheRangesTheyName) {
  const std::string dir = std::string(EXG_SOURCE_DIR) + "/bringup/params/variations/";
  const EpisodeRanges large = load_episode_ranges(dir + "large_boxes.yaml"), defaults;
  EXPECT_EQ(large.size_x.lo, 0.20);
  EXPECT_EQ(large.size_y.hi, 0.30);
  EXPECT_EQ(large.size_z.lo, defaults.size_z.lo);
  EXPECT_EQ(large.friction.hi, defaults.friction.hi);
  EXPECT_EQ(load_episode_ranges("").density.hi, defaults.density.hi);
  for (const char* name : {"default", "heavy", "large_boxes", "low_friction", "thin", "wide"})
    EXPECT_NO_THROW(sample_episode(3, load_episode_ranges(dir + name + ".yaml"))) << name;
  EXPECT_THROW(load_episode_ranges(dir + "no_such_variation.yaml"), std::runtime_error);
}

TEST(World, ResetIsDeterministicBitForBit) {
  World a(kScene), b(kScene);
  a.reset(sample_episode(7));
  b.reset(sample_episode(7));
  const auto ta = a.box_truth(), tb = b.box_truth();
  EXPECT_EQ(std::memcmp(ta.position, tb.position, sizeof ta.position), 0);
  EXPECT_EQ(std::memcmp(ta.quaternion, tb.quaternion, sizeof ta.quaternion), 0);
  // The box rests flat on the bin floor.
  EXPECT_NEAR(ta.position[2], 0.01 + ta.size[2] / 2, 0.002);
  EXPECT_NEAR(std::abs(ta.quaternion[0] * ta.quaternion[0] + ta.quaternion[3] * ta.quaternion[3]), 1.0, 1e-3);
  a.reset(sample_episode(8));
  EXPECT_NE(a.box_truth().size[0], ta.size[0]);
}

TEST(World, JointTrajectoryReachesItsGoal) {
  World w(kScene);
  w.reset(sample_episode(3));
  TrajectoryPoint goal;
  goal.time_from_start = 2.0;
  goal.positions = kHomeJoints;
  goal.positions[0] += 0.4;
  goal.positions[3] += 0.3;
  goal.positions[5] -= 0.2;
  const auto r = run_trajectory(w, {goal}, {});
  EXPECT_TRUE(r.ok) << r.abort_reason;
  const auto q = w.robot_state().q;
  for (int i = 0; i < kArmDof; ++i) EXPECT_NEAR(q[i], goal.positions[i], 0.02) << "joint " << i + 1;
}

TEST(World, BadCommandsGetClearErrors) {
  World w(kScene);
  w.reset(sample_episode(3));
  TrajectoryPoint p;
  p.time_from_start = 1;
  p.positions = kHomeJoints;
  p.positions[3] = 0.5;
  EXPECT_EQ(run_trajectory(w, {p}, {}).abort_reason,
            "invalid: point 0: joint4 = 0.5 rad is outside its limits [-3.0718, -0.0698]");
  p.positions = kHomeJoints;
  p.positions[1] = std::nan("");
  EXPECT_EQ(run_trajectory(w, {p}, {}).abort_reason, "invalid: point 0: NaN or Inf in the trajectory");
  EXPECT_EQ(run_trajectory(w, {}, {}).abort_reason, "invalid: trajectory has no points");
  const double zero[3] = {0, 0, 0};
  EXPECT_EQ(run_push(w, zero, 0.1, 0.1, {}).abort_reason, "invalid: push direction is zero, NaN or Inf");
  EXPECT_EQ(run_gripper(w, 0.2, 10, {}).abort_reason, "invalid: gripper width must be in [0, 0.080000] m");
}

TEST(World, FusedCloudLiesOnTheTrueBoxSurface) {
  World w(kScene);
  EpisodeSpec e = sample_episode(11);
  e.position[0] = 0.5, e.position[1] = 0.02, e.yaw = 0.4;  // in the open: no wall within 2 cm
  w.reset(e);
  DepthCameras cams(w.model(), 640, 480);
  const auto images = cams.render(w.data());
  ASSERT_EQ(images.size(), 3u);
  CloudOptions o;
  o.voxel_m = 0;
  const auto cloud = fuse_cloud(images, o);
  const auto box = w.box_truth();
  int near = 0, far = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float* p = &cloud.xyz[3 * i];
    if (p[2] < 0.012) continue;  // bin floor
    const double d = box_surface_distance(box, p);
    if (d > 0.02) continue;      // other things: walls, robot
    ++near;
    if (std::abs(d) > 0.005) ++far;
  }
  EXPECT_GT(near, 1000) << "the cameras see the box";
  EXPECT_LT(far, near / 100) << far << " of " << near << " box points are more than 5 mm off its surface";
  const auto down = fuse_cloud(images, CloudOptions{});
  EXPECT_LT(down.size(), cloud.size() / 2) << "voxel grid downsamples";
  EXPECT_GT(down.size(), 1000u);
}

TEST(World, PushMovesTheBoxInThePushedDirection) {
  World w(kScene);
  EpisodeSpec e = sample_episode(5);
  e.size[0] = 0.15, e.size[1] = 0.12, e.size[2] = 0.05, e.yaw = 0;
  e.position[0] = 0.50, e.position[1] = 0.0, e.position[2] = 0.01 + 0.025 + 0.001;
  w.reset(e);
  const auto before = w.box_truth();
  // Hand down beside the box's -x face, then push along +x.
  const auto s = w.robot_state();
  const double to_side[3] = {before.position[0] - 0.075 - 0.04 - s.ee_position[0], 0, 0};
  ASSERT_TRUE(run_push(w, to_side, std::abs(to_side[0]), 0.2, {}).ok);
  const double down[3] = {0, 0, -1};
  const double depth = w.robot_state().ee_position[2] - 0.035;
  auto r = run_push(w, down, depth, 0.2, {});
  ASSERT_TRUE(r.ok) << r.abort_reason;
  const double forward[3] = {1, 0, 0};
  ExecOptions o;
  o.max_contact_force_N = 80;
  r = run_push(w, forward, 0.08, 0.1, o);
  EXPECT_TRUE(r.ok) << r.abort_reason;
  const auto after = w.box_truth();
  EXPECT_GT(after.position[0] - before.position[0], 0.03);
  EXPECT_LT(std::abs(after.position[1] - before.position[1]), 0.02);
}

TEST(World, GripperClosesOnAThinBoxStandingOnItsSideAndLiftsIt) {
  World w(kScene);
  EpisodeSpec e = sample_episode(2);
  e.size[0] = 0.12, e.size[1] = 0.04, e.size[2] = 0.10, e.yaw = 0, e.density = 150;
  e.position[0] = 0.45, e.position[1] = 0.0, e.position[2] = 0.01 + 0.05 + 0.001;
  w.reset(e);
  const double over[3] = {0.45 - w.robot_state().ee_position[0], 0, 0};
  ASSERT_TRUE(run_push(w, over, std::abs(over[0]), 0.2, {}).ok);
  const double down[3] = {0, 0, -1};
  ASSERT_TRUE(run_push(w, down, w.robot_state().ee_position[2] - 0.08, 0.2, {}).ok);
  auto r = run_gripper(w, 0.0, 40, {});
  ASSERT_TRUE(r.ok) << r.abort_reason;
  EXPECT_NEAR(w.robot_state().finger_width, 0.04, 0.005) << "squeezed, barely into the box";
  EXPECT_TRUE(w.box_between_fingers());
  const double z0 = w.box_truth().position[2];
  const double up[3] = {0, 0, 1};
  r = run_push(w, up, 0.15, 0.1, {});
  ASSERT_TRUE(r.ok) << r.abort_reason;
  for (int i = 0; i < 500; ++i) w.step();  // hold 1 s
  EXPECT_GT(w.box_truth().position[2] - z0, 0.10);
  EXPECT_TRUE(w.box_between_fingers());
}

}  // namespace
}  // namespace exg::sim
