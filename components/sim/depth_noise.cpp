#include "components/sim/depth_noise.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>

namespace exg::sim {

namespace {

std::mt19937_64 generator(uint64_t seed, uint64_t stream) {
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32), static_cast<uint32_t>(stream)};
  return std::mt19937_64(seq);
}

// One 64-bit seed from several numbers, through the standard's seed sequence.
uint64_t combine(std::initializer_list<uint64_t> parts) {
  std::vector<uint32_t> words;
  for (uint64_t p : parts) words.insert(words.end(), {static_cast<uint32_t>(p), static_cast<uint32_t>(p >> 32)});
  std::seed_seq seq(words.begin(), words.end());
  uint32_t out[2];
  seq.generate(out, out + 2);
  return (static_cast<uint64_t>(out[1]) << 32) | out[0];
}

// Focal length in pixels of the image's pinhole (square pixels, fovy across the rows).
double focal_px(const CameraImage& img) { return 0.5 * img.height / std::tan(img.fovy_deg * M_PI / 360.0); }

}  // namespace

void apply_depth_noise(CameraImage& img, const DepthSensorModel& m, uint64_t seed) {
  if (!m.enabled) return;
  const int W = img.width, H = img.height;
  const std::vector<float> perfect = img.depth;
  auto at = [&](int r, int c) { return perfect[static_cast<std::size_t>(r) * W + c]; };
  const double f = focal_px(img);
  std::vector<bool> missing(perfect.size(), false);

  // The stereo shadow: a background pixel that the second imager, a baseline to the
  // side, cannot see past a nearer edge. Its width in pixels is the disparity step
  // f b (1/z_near - 1/z_far); the band lies on one side of each near object.
  const int max_band = 40;
  for (int r = 0; r < H; ++r) {
    for (int c = 0; c < W; ++c) {
      const double z = at(r, c);
      if (z <= 0) continue;
      for (int k = 1; k <= max_band && c + k < W; ++k) {
        const double zn = at(r, c + k);
        if (zn <= 0 || zn > z - m.edge_jump_m) continue;
        if (k <= f * m.baseline_m * (1 / zn - 1 / z)) {
          missing[static_cast<std::size_t>(r) * W + c] = true;
          break;
        }
      }
    }
  }

  // Grazing surfaces: the angle between the pixel's ray and the surface normal from
  // its neighbours. Pixels beside an edge have no such normal and are left to the
  // edge effects. (From 1 m at this focal length, a surface at the limit already
  // steps more than edge_jump_m from pixel to pixel, so such pixels count as edges
  // and few drop for grazing: a gap of the model, README.md says so.)
  const double cos_limit = std::cos(m.grazing_limit_deg * M_PI / 180.0);
  auto point = [&](int r, int c) {
    const double z = at(r, c);
    return Eigen::Vector3d((c + 0.5 - 0.5 * W) / f * z, (0.5 * H - (r + 0.5)) / f * z, -z);
  };
  std::vector<bool> edge(perfect.size(), false);
  for (int r = 1; r + 1 < H; ++r) {
    for (int c = 1; c + 1 < W; ++c) {
      const double z = at(r, c);
      if (z <= 0) continue;
      bool is_edge = false;
      for (const auto& [dr, dc] : {std::pair{0, 1}, {0, -1}, {1, 0}, {-1, 0}}) {
        const double zn = at(r + dr, c + dc);
        if (zn <= 0 || std::abs(zn - z) > m.edge_jump_m) is_edge = true;
      }
      const std::size_t i = static_cast<std::size_t>(r) * W + c;
      edge[i] = is_edge;
      if (is_edge) continue;
      const Eigen::Vector3d n = (point(r, c + 1) - point(r, c - 1)).cross(point(r - 1, c) - point(r + 1, c));
      const Eigen::Vector3d ray = point(r, c).normalized();
      if (std::abs(n.normalized().dot(ray)) < cos_limit) missing[i] = true;
    }
  }

  std::mt19937_64 rng = generator(seed, 0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int r = 0; r < H; ++r) {
    for (int c = 0; c < W; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * W + c;
      double z = perfect[i];
      // Lateral noise: an edge pixel reads the depth a fraction of a pixel away,
      // so edges fray by about lateral_noise_px.
      if (edge[i] && m.lateral_noise_px > 0) {
        const int rr = std::clamp(r + static_cast<int>(std::lround(m.lateral_noise_px * gauss(rng))), 0, H - 1);
        const int cc = std::clamp(c + static_cast<int>(std::lround(m.lateral_noise_px * gauss(rng))), 0, W - 1);
        z = at(rr, cc);
      }
      const double noise = gauss(rng), drop = uniform(rng);
      if (z <= 0 || missing[i] || drop < m.dropout) {
        img.depth[i] = 0;
        continue;
      }
      z += m.axial_sigma(z) * noise;
      if (m.depth_unit_m > 0) z = std::round(z / m.depth_unit_m) * m.depth_unit_m;
      img.depth[i] = static_cast<float>(std::max(z, 0.0));
    }
  }
}

void apply_calibration_error(CameraImage& img, const DepthSensorModel& m, uint64_t seed) {
  if (!m.enabled) return;
  std::mt19937_64 rng = generator(seed, 1);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::Vector3d t, w;
  for (int k = 0; k < 3; ++k) t[k] = m.calibration_translation_m * gauss(rng);
  for (int k = 0; k < 3; ++k) w[k] = m.calibration_rotation_deg * M_PI / 180.0 * gauss(rng);
  const Eigen::Matrix3d error =
      w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R;
  for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = img.rotation[i];
  const Eigen::Matrix3d believed = error * R;
  for (int i = 0; i < 9; ++i) img.rotation[i] = believed(i / 3, i % 3);
  for (int k = 0; k < 3; ++k) img.position[k] += t[k];
}

std::vector<CameraImage> sense(std::vector<CameraImage> images, const DepthSensorModel& m, uint64_t episode_seed,
                               double time_s) {
  if (!m.enabled) return images;
  const auto time_us = static_cast<uint64_t>(std::llround(time_s * 1e6));
  for (std::size_t k = 0; k < images.size(); ++k) {
    apply_depth_noise(images[k], m, combine({episode_seed, time_us, k, 0}));
    apply_calibration_error(images[k], m, combine({episode_seed, k, 1}));
  }
  return images;
}

}  // namespace exg::sim
