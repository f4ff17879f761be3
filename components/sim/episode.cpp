#include "components/sim/episode.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace exg::sim {

namespace {

// A uniform double from the raw 64-bit engine: std::uniform_real_distribution is
// implementation-defined, this is the same everywhere.
double uniform(std::mt19937_64& rng, Range r) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return r.lo + u * (r.hi - r.lo);
}

void check(Range r, const char* name) {
  if (!(r.lo <= r.hi) || !std::isfinite(r.lo) || !std::isfinite(r.hi))
    throw std::invalid_argument(std::string("episode range ") + name + " must be finite with lo <= hi");
}

}  // namespace

EpisodeSpec sample_episode(uint64_t seed, const EpisodeRanges& ranges, const planners::BinInside& bin) {
  check(ranges.size_x, "size_x");
  check(ranges.size_y, "size_y");
  check(ranges.size_z, "size_z");
  check(ranges.density, "density");
  check(ranges.friction, "friction");
  // Yawed to 0 or 90 degrees, any box whose longer side fits the bin's shorter one fits.
  if (std::max(ranges.size_x.hi, ranges.size_y.hi) / 2 + 0.005 > std::min(bin.half_x, bin.half_y))
    throw std::invalid_argument("the largest box does not fit in the bin");

  std::mt19937_64 rng(seed);
  EpisodeSpec e;
  e.seed = seed;
  e.size[0] = uniform(rng, ranges.size_x);
  e.size[1] = uniform(rng, ranges.size_y);
  e.size[2] = uniform(rng, ranges.size_z);
  e.density = uniform(rng, ranges.density);
  e.friction = uniform(rng, ranges.friction);
  const double hx = e.size[0] / 2, hy = e.size[1] / 2;
  const bool at_wall = uniform(rng, {0, 1}) < ranges.wall_probability;
  // Margin so the box never starts touching a wall it is not meant to touch.
  constexpr double kMargin = 0.003;

  for (int attempt = 0; attempt < 1000; ++attempt) {
    int wall = -1;  // +x, -x, +y, -y
    if (at_wall) {
      wall = std::min(3, static_cast<int>(uniform(rng, {0, 4})));
      const bool quarter = uniform(rng, {0, 1}) < 0.5;  // which box side faces the wall
      e.yaw = (quarter ? M_PI / 2 : 0.0) + uniform(rng, {-ranges.wall_yaw_jitter, ranges.wall_yaw_jitter});
    } else {
      e.yaw = uniform(rng, {-M_PI, M_PI});
    }
    // Half extents of the yawed footprint along the world axes.
    const double ex = std::abs(std::cos(e.yaw)) * hx + std::abs(std::sin(e.yaw)) * hy;
    const double ey = std::abs(std::sin(e.yaw)) * hx + std::abs(std::cos(e.yaw)) * hy;
    const double free_x = bin.half_x - ex - kMargin, free_y = bin.half_y - ey - kMargin;
    if (free_x < 0 || free_y < 0) continue;  // this yaw does not fit: draw again
    e.position[0] = bin.center_x + uniform(rng, {-free_x, free_x});
    e.position[1] = bin.center_y + uniform(rng, {-free_y, free_y});
    e.placement = "open";
    if (wall >= 0) {
      // Slide the box onto the drawn wall, 1 mm short of touching.
      constexpr double kGap = 0.001;
      static const char* names[] = {"wall +x", "wall -x", "wall +y", "wall -y"};
      e.placement = names[wall];
      if (wall == 0) e.position[0] = bin.center_x + bin.half_x - ex - kGap;
      if (wall == 1) e.position[0] = bin.center_x - bin.half_x + ex + kGap;
      if (wall == 2) e.position[1] = bin.center_y + bin.half_y - ey - kGap;
      if (wall == 3) e.position[1] = bin.center_y - bin.half_y + ey + kGap;
    }
    e.position[2] = bin.floor_z + e.size[2] / 2 + 0.001;
    return e;
  }
  throw std::invalid_argument("could not place the box in the bin");
}

EpisodeRanges load_episode_ranges(const std::string& file) {
  EpisodeRanges ranges;
  if (file.empty()) return ranges;
  YAML::Node y;
  try {
    y = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("cannot read the ranges in " + file + ": " + e.what());
  }
  for (const auto& [name, range] : kRangeParameters) {
    const YAML::Node v = y[name];
    if (!v) continue;
    if (!v.IsSequence() || v.size() != 2 || v[0].as<double>() > v[1].as<double>())
      throw std::runtime_error(file + ": '" + name + "' must be [min, max]");
    ranges.*range = {v[0].as<double>(), v[1].as<double>()};
  }
  return ranges;
}

}  // namespace exg::sim
