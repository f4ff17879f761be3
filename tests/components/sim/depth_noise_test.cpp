// The depth sensor model: its statistics on a flat plane match its parameters, its
// missing pixels lie at edges and not on the open floor, it is seeded, and the
// fixture registration undoes a camera's calibration error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include <Eigen/Core>

#include "components/sim/cloud.hpp"
#include "components/sim/depth_noise.hpp"
#include "components/sim/world.hpp"

namespace exg::sim {
namespace {

// A camera looking straight at a wall at depth z: every pixel reads z.
CameraImage flat_plane(double z, int width = 320, int height = 240) {
  CameraImage img;
  img.name = "flat";
  img.width = width;
  img.height = height;
  img.fovy_deg = 55;
  img.depth.assign(static_cast<std::size_t>(width) * height, static_cast<float>(z));
  for (int i = 0; i < 9; ++i) img.rotation[i] = i % 4 == 0 ? 1 : 0;
  return img;
}

struct Stats {
  double mean = 0, sd = 0, missing = 0;
};

Stats stats(const CameraImage& img) {
  double sum = 0, sq = 0;
  std::size_t n = 0;
  for (float d : img.depth)
    if (d > 0) sum += d, sq += static_cast<double>(d) * d, ++n;
  Stats s;
  s.mean = sum / static_cast<double>(n);
  s.sd = std::sqrt(sq / static_cast<double>(n) - s.mean * s.mean);
  s.missing = 1.0 - static_cast<double>(n) / static_cast<double>(img.depth.size());
  return s;
}

TEST(DepthNoise, OnAFlatPlaneTheSpreadIsTheModelsAndGrowsWithTheSquareOfDepth) {
  const DepthSensorModel m;
  double previous_sd = 0;
  for (const double z : {0.7, 1.0, 1.2}) {
    CameraImage img = flat_plane(z);
    apply_depth_noise(img, m, 7);
    const Stats s = stats(img);
    // Quantisation to 1 mm adds unit^2/12 to the variance.
    const double expected = std::sqrt(std::pow(m.axial_sigma(z), 2) + m.depth_unit_m * m.depth_unit_m / 12);
    EXPECT_NEAR(s.mean, z, 0.0002) << "at " << z << " m";
    EXPECT_NEAR(s.sd, expected, 0.05 * expected) << "at " << z << " m";
    EXPECT_GT(s.sd, previous_sd);
    // Nothing is missing on a plane seen head on but the random dropout.
    EXPECT_NEAR(s.missing, m.dropout, 0.0015) << "at " << z << " m";
    previous_sd = s.sd;
  }
}

TEST(DepthNoise, DepthIsReportedInTheSensorsUnit) {
  DepthSensorModel m;
  m.axial_noise_at_1m_m = 0.004;
  CameraImage img = flat_plane(1.0);
  apply_depth_noise(img, m, 3);
  for (float d : img.depth) {
    if (d <= 0) continue;
    ASSERT_NEAR(std::round(d / m.depth_unit_m) * m.depth_unit_m, d, 1e-6);
  }
}

TEST(DepthNoise, TheSameSeedGivesTheSameImageAndAnotherSeedAnother) {
  const DepthSensorModel m;
  CameraImage a = flat_plane(1.0), b = flat_plane(1.0), c = flat_plane(1.0);
  apply_depth_noise(a, m, 11);
  apply_depth_noise(b, m, 11);
  apply_depth_noise(c, m, 12);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_NE(a.depth, c.depth);
}

TEST(DepthNoise, OffLeavesTheImageAsRendered) {
  const DepthSensorModel off{.enabled = false};
  CameraImage img = flat_plane(1.0);
  const auto before = img.depth;
  const auto out = sense({img}, off, 5, 0.3);
  EXPECT_EQ(out[0].depth, before);
  EXPECT_EQ(std::vector<double>(out[0].position, out[0].position + 3), std::vector<double>(3, 0.0));
}

TEST(DepthNoise, CalibrationErrorIsOfTheModelsSizeAndFixedPerCameraAndEpisode) {
  const DepthSensorModel m;
  double sq_t = 0, sq_r = 0;
  const int n = 400;
  for (int k = 0; k < n; ++k) {
    CameraImage img = flat_plane(1.0, 16, 16);
    apply_calibration_error(img, m, static_cast<uint64_t>(k));
    for (int i = 0; i < 3; ++i) sq_t += img.position[i] * img.position[i];
    // The rotation's angle from the trace.
    const double angle = std::acos(std::clamp((img.rotation[0] + img.rotation[4] + img.rotation[8] - 1) / 2, -1.0, 1.0));
    sq_r += angle * angle;
  }
  // Three axes of sigma each: the mean square norm is 3 sigma^2.
  EXPECT_NEAR(std::sqrt(sq_t / n / 3), m.calibration_translation_m, 0.1 * m.calibration_translation_m);
  EXPECT_NEAR(std::sqrt(sq_r / n / 3) * 180 / M_PI, m.calibration_rotation_deg, 0.1 * m.calibration_rotation_deg);

  // Two captures of one episode share each camera's error; the pixels differ.
  const CameraImage img = flat_plane(1.0, 16, 16);
  const auto first = sense({img, img}, m, 42, 0.3), later = sense({img, img}, m, 42, 1.7);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(std::vector<double>(first[k].position, first[k].position + 3),
              std::vector<double>(later[k].position, later[k].position + 3));
    EXPECT_NE(first[k].depth, later[k].depth);
  }
  EXPECT_NE(first[0].position[0], first[1].position[0]);
}

TEST(DepthSensorFile, TheShippedFileIsTheDefaultAndBadValuesAreNamed) {
  const DepthSensorModel shipped = load_depth_sensor(EXG_SOURCE_DIR "/bringup/params/depth_sensor.yaml"), defaults;
  EXPECT_TRUE(shipped.enabled);
  EXPECT_DOUBLE_EQ(shipped.axial_noise_at_1m_m, defaults.axial_noise_at_1m_m);
  EXPECT_DOUBLE_EQ(shipped.calibration_rotation_deg, defaults.calibration_rotation_deg);
  EXPECT_FALSE(load_depth_sensor(EXG_SOURCE_DIR "/bringup/params/depth_perfect.yaml").enabled);

  const std::string bad = ::testing::TempDir() + "/bad_sensor.yaml";
  std::ofstream(bad) << "dropout: 1.5\n";
  try {
    load_depth_sensor(bad);
    FAIL() << "a dropout of 1.5 was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'dropout' = 1.5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_depth_sensor(::testing::TempDir() + "/no_such_sensor.yaml"), std::runtime_error);
}

// A seeded scene, rendered once for the tests below.
struct Scene {
  World world{EXG_SOURCE_DIR "/models/scene.xml"};
  DepthCameras cameras{world.model(), 640, 480};
  std::vector<CameraImage> images;
  explicit Scene(uint64_t seed) {
    world.reset(sample_episode(seed));
    images = cameras.render(world.data());
  }
};

// World point of pixel (r, c), as depth_to_points makes it.
Eigen::Vector3d world_point(const CameraImage& img, int r, int c) {
  const double f = 0.5 * img.height / std::tan(img.fovy_deg * M_PI / 360.0);
  const double z = img.depth[static_cast<std::size_t>(r) * img.width + c];
  const Eigen::Vector3d camera((c + 0.5 - 0.5 * img.width) / f * z, (0.5 * img.height - (r + 0.5)) / f * z, -z);
  Eigen::Matrix3d R;
  for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = img.rotation[i];
  return Eigen::Vector3d(img.position[0], img.position[1], img.position[2]) + R * camera;
}

TEST(DepthNoise, PixelsGoMissingAtTheBoxsEdgesAndNotOnTheOpenFloor) {
  Scene scene(3);
  const DepthSensorModel m;
  const CameraImage& perfect = scene.images[0];
  CameraImage noisy = perfect;
  apply_depth_noise(noisy, m, 1);
  const int W = perfect.width, H = perfect.height;
  auto z = [&](int r, int c) { return perfect.depth[static_cast<std::size_t>(r) * W + c]; };
  std::size_t edge = 0, edge_missing = 0, floor = 0, floor_missing = 0;
  const auto box = scene.world.box_truth();
  for (int r = 6; r + 6 < H; ++r) {
    for (int c = 6; c + 6 < W; ++c) {
      if (z(r, c) <= 0) continue;
      const bool missing = noisy.depth[static_cast<std::size_t>(r) * W + c] == 0;
      // The far side of an edge, where the second imager's view is blocked: a
      // nearer surface begins within two pixels on the baseline's side.
      if (z(r, c + 1) > 0 && z(r, c + 1) < z(r, c) - m.edge_jump_m) {
        ++edge, edge_missing += missing;
        continue;
      }
      bool near_edge = false;
      for (int d = -4; d <= 4 && !near_edge; ++d)
        near_edge = std::abs(z(r, c + d) - z(r, c)) > m.edge_jump_m || std::abs(z(r + d, c) - z(r, c)) > m.edge_jump_m;
      if (near_edge) continue;
      // The open floor: on the bin floor, well away from the box and the walls.
      const Eigen::Vector3d p = world_point(perfect, r, c);
      const double from_box = std::hypot(p.x() - box.position[0], p.y() - box.position[1]);
      if (std::abs(p.z() - 0.01) < 0.001 && from_box > 0.2 && std::abs(p.x() - 0.5) < 0.17 && std::abs(p.y()) < 0.21)
        ++floor, floor_missing += missing;
    }
  }
  ASSERT_GT(edge, 100u);
  ASSERT_GT(floor, 1000u);
  const double at_edges = static_cast<double>(edge_missing) / edge, on_floor = static_cast<double>(floor_missing) / floor;
  EXPECT_GT(at_edges, 50 * m.dropout) << edge_missing << " of " << edge << " edge pixels missing";
  EXPECT_LT(on_floor, 3 * m.dropout) << floor_missing << " of " << floor << " floor pixels missing";
}

TEST(FuseCloud, RegistrationToTheFixturePutsEveryCameraBackOnTheFloorAndWalls) {
  Scene scene(5);
  DepthSensorModel calibration_only;
  calibration_only.axial_noise_at_1m_m = calibration_only.lateral_noise_px = calibration_only.dropout = 0;
  calibration_only.depth_unit_m = calibration_only.baseline_m = 0;
  calibration_only.grazing_limit_deg = 90;
  const auto images = sense(scene.images, calibration_only, 5, scene.world.time());
  // The 95th percentile of how far the open floor and the walls' inner faces are
  // from where they truly are, camera by camera: an error along the floor (x, y,
  // yaw) shows on the walls.
  auto worst_error = [&](bool registered) {
    double worst = 0;
    for (const auto& image : images) {
      CloudOptions o;
      o.voxel_m = 0;
      o.register_cameras = registered;
      const auto cloud = fuse_cloud({image}, o);
      std::vector<double> floor, walls;
      for (std::size_t i = 0; i < cloud.xyz.size(); i += 3) {
        const double x = cloud.xyz[i], y = cloud.xyz[i + 1], z = cloud.xyz[i + 2];
        const bool inside_x = std::abs(x - 0.5) < 0.17, inside_y = std::abs(y) < 0.21;
        if (inside_x && inside_y && z < 0.02) floor.push_back(std::abs(z - 0.01));
        if (z > 0.04 && z < 0.09 && inside_y && std::abs(std::abs(x - 0.5) - 0.215) < 0.006)
          walls.push_back(std::abs(std::abs(x - 0.5) - 0.215));
        if (z > 0.04 && z < 0.09 && inside_x && std::abs(std::abs(y) - 0.26) < 0.006)
          walls.push_back(std::abs(std::abs(y) - 0.26));
      }
      for (auto* d : {&floor, &walls}) {
        EXPECT_GT(d->size(), 100u) << image.name;
        std::sort(d->begin(), d->end());
        worst = std::max(worst, d->at(d->size() * 95 / 100));
      }
    }
    return worst;
  };
  const double raw = worst_error(false), registered = worst_error(true);
  EXPECT_GT(raw, 0.002) << "the calibration error should be visible";
  EXPECT_LT(registered, 0.001) << "raw " << raw;
}

TEST(DepthSensorFile, UnknownKeysAreRefused) {
  const std::string typo = ::testing::TempDir() + "/typo_sensor.yaml";
  std::ofstream(typo) << "axial_noise_1m: 0.002\n";
  try {
    load_depth_sensor(typo);
    FAIL() << "a misspelt key was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'axial_noise_1m'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace exg::sim
