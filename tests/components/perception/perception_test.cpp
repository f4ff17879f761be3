// Perception on synthetic clouds and on clouds rendered by the sim.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>

#include "components/perception/perception.hpp"
#include "components/sim/cloud.hpp"
#include "components/sim/depth_noise.hpp"
#include "components/sim/world.hpp"

namespace exg::perception {
namespace {

Eigen::Vector3d sorted(Eigen::Vector3d v) {
  std::sort(v.data(), v.data() + 3);
  return v;
}

TEST(Perception, BoxFitIsRobustToMissingBottomAndHiddenSide) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.5, 0.05, 0.01 + 0.025);
  const Eigen::Vector3d size(0.18, 0.12, 0.05);
  std::vector<float> seen;
  const auto all = sample_box_surface(pose, size, 0.004);
  for (std::size_t i = 0; i < all.size(); i += 3) {
    const Eigen::Vector3d local = pose.inverse() * Eigen::Vector3d(all[i], all[i + 1], all[i + 2]);
    if (local.z() < -size.z() / 2 + 1e-6) continue;  // bottom: on the floor, never seen
    if (local.x() > size.x() / 2 - 1e-6) continue;   // one side hidden against a wall
    seen.insert(seen.end(), all.begin() + i, all.begin() + i + 3);
  }
  const auto est = fit_box(seen, 0.01);
  EXPECT_EQ(est.method, "box");
  EXPECT_LT((sorted(est.box_size) - sorted(size)).cwiseAbs().maxCoeff(), 0.005) << est.box_size.transpose();
  EXPECT_LT((est.box_pose.translation() - pose.translation()).norm(), 0.005);
  EXPECT_LT(est.fit_residual_m, 0.002);
  EXPECT_GT(est.completed.size(), seen.size()) << "the unseen faces are completed";
}

TEST(Perception, BadCloudsAreNamed) {
  auto error = [](const std::vector<float>& xyz) {
    try {
      estimate_object(xyz);
    } catch (const PerceptionError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error({}), "the cloud is empty");
  EXPECT_EQ(error({1, 2}), "the cloud has 2 values, not a multiple of 3");
  EXPECT_EQ(error(std::vector<float>(30, NAN)), "all 10 points are NaN or Inf");
  EXPECT_EQ(error(std::vector<float>(30000000, 0.0f)), "the cloud has 10000000 points, more than the limit of 2000000");
  EXPECT_EQ(error({0.5f, 0.0f, 0.0105f}), "no object in the bin (0 points above the floor)");
}

class Rendered : public ::testing::TestWithParam<uint64_t> {};

TEST_P(Rendered, SegmentsAndFitsTheBox) {
  sim::World world(EXG_SOURCE_DIR "/models/scene.xml");
  world.reset(sim::sample_episode(GetParam()));
  sim::DepthCameras cams(world.model(), 640, 480);
  const auto cloud = sim::fuse_cloud(cams.render(world.data()), {});
  const auto est = estimate_object(cloud.xyz);

  const auto t = world.box_truth();
  Eigen::Isometry3d true_pose = Eigen::Isometry3d::Identity();
  true_pose.translation() = Eigen::Vector3d(t.position[0], t.position[1], t.position[2]);
  true_pose.linear() = Eigen::Quaterniond(t.quaternion[0], t.quaternion[1], t.quaternion[2], t.quaternion[3]).toRotationMatrix();
  const Eigen::Vector3d true_size(t.size[0], t.size[1], t.size[2]);
  EXPECT_LT((sorted(est.box_size) - sorted(true_size)).cwiseAbs().maxCoeff(), 0.01)
      << "fitted " << est.box_size.transpose() << " true " << true_size.transpose() << " (" << world.episode().placement << ")";
  EXPECT_LT((est.box_pose.translation() - true_pose.translation()).norm(), 0.01);

  // Points from the box: nearer its true surface (within 3 mm) than the floor or a wall.
  const PerceptionParams p;
  auto nearest_other = [&](const Eigen::Vector3d& q) {
    const double walls = std::min({std::abs(q.x() - (p.bin.center_x + p.bin.half_x)),
                                   std::abs(q.x() - (p.bin.center_x - p.bin.half_x)),
                                   std::abs(q.y() - (p.bin.center_y + p.bin.half_y)),
                                   std::abs(q.y() - (p.bin.center_y - p.bin.half_y))});
    return std::min(walls, std::abs(q.z() - p.bin.floor_z));
  };
  auto key = [](const float* q) { return std::make_tuple(q[0], q[1], q[2]); };
  std::set<std::tuple<float, float, float>> truth, found;
  for (std::size_t i = 0; i < cloud.xyz.size(); i += 3) {
    const Eigen::Vector3d q(cloud.xyz[i], cloud.xyz[i + 1], cloud.xyz[i + 2]);
    const double d = std::abs(box_surface_distance(true_pose, true_size, q));
    if (d < 0.003 && d < nearest_other(q)) truth.insert(key(&cloud.xyz[i]));
  }
  for (std::size_t i = 0; i < est.visible.size(); i += 3) found.insert(key(&est.visible[i]));
  std::size_t both = 0;
  for (const auto& k : found) both += truth.count(k);
  const double iou = static_cast<double>(both) / static_cast<double>(truth.size() + found.size() - both);
  EXPECT_GE(iou, 0.95) << "truth " << truth.size() << " found " << found.size() << " both " << both;
}

INSTANTIATE_TEST_SUITE_P(Seeds, Rendered, ::testing::Range<uint64_t>(0, 8));

// Through the default depth sensor model (noise, missing pixels, calibration error,
// the cameras registered to the bin): the box within 5 mm and 3 degrees in at least
// 90 % of seeds 0-19 (the box-fit bench, bench/box_fit_bench.cpp, finds 97.5 % of
// seeds 0-199; of these twenty it misses none).
TEST(Perception, NoisyScenesFitTheBoxWithinFiveMillimetresAndThreeDegrees) {
  sim::World world(EXG_SOURCE_DIR "/models/scene.xml");
  sim::DepthCameras cams(world.model(), 640, 480);
  const sim::DepthSensorModel sensor = sim::load_depth_sensor(EXG_SOURCE_DIR "/bringup/params/depth_sensor.yaml");
  int within = 0;
  const int seeds = 20;
  for (uint64_t seed = 0; seed < seeds; ++seed) {
    world.reset(sim::sample_episode(seed));
    sim::CloudOptions co;
    co.register_cameras = sensor.miscalibrated();
    const auto cloud = sim::fuse_cloud(sim::sense(cams.render(world.data()), sensor, seed, world.time()), co);
    PerceptionParams p;
    std::vector<Eigen::Vector3d> origins;
    for (const auto& o : cloud.camera_origins) origins.emplace_back(o[0], o[1], o[2]);
    p.depth_sigma_m = depth_sigma_at_bin(sensor.axial_noise_at_1m_m, origins, p.bin);
    ASSERT_GT(p.depth_sigma_m, 0.001);
    const auto est = estimate_object(cloud.xyz, p);

    const auto t = world.box_truth();
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(t.quaternion[0], t.quaternion[1], t.quaternion[2], t.quaternion[3]).toRotationMatrix();
    double centre = (est.box_pose.translation() - Eigen::Vector3d(t.position[0], t.position[1], t.position[2])).norm();
    double edge = 0, angle = 0;
    for (int i = 0; i < 3; ++i) {
      int j = 0;
      for (int k = 1; k < 3; ++k)
        if (std::abs(R.col(i).dot(est.box_pose.linear().col(k))) > std::abs(R.col(i).dot(est.box_pose.linear().col(j)))) j = k;
      angle = std::max(angle, std::acos(std::min(1.0, std::abs(R.col(i).dot(est.box_pose.linear().col(j))))) * 180 / M_PI);
      edge = std::max(edge, std::abs(est.box_size[j] - t.size[i]));
    }
    const bool ok = centre <= 0.005 && edge <= 0.005 && angle <= 3.0;
    within += ok;
    if (!ok) std::printf("seed %llu: centre %.1f mm, edge %.1f mm, axes %.2f deg\n", static_cast<unsigned long long>(seed),
                         1e3 * centre, 1e3 * edge, angle);
  }
  EXPECT_GE(within, 18) << "of " << seeds;
}

}  // namespace
}  // namespace exg::perception
