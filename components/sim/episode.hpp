// Samples the episodes of the benchmark: one box, wider than the gripper's stroke,
// lying flat in the bin — against a wall or in the open — with randomised density
// and bin/table friction. Pure: the same seed gives the same episode, bit for bit.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "planners/scene_facts.hpp"

namespace exg::sim {

struct Range {
  double lo;
  double hi;
};

struct EpisodeRanges {
  Range size_x{0.10, 0.25};        // m, box footprint
  Range size_y{0.10, 0.25};        // m
  Range size_z{0.03, 0.07};        // m, box height
  Range density{50.0, 170.0};      // kg/m^3
  Range friction{0.3, 0.8};        // table and bin sliding friction
  double wall_probability = 0.5;   // share of boxes placed against a wall
  double wall_yaw_jitter = 0.15;   // rad, yaw noise of a box against a wall
};

struct EpisodeSpec {
  uint64_t seed = 0;
  double size[3]{};      // full edge lengths, m
  double position[3]{};  // box centre, world frame
  double yaw = 0;        // rad about world z
  double density = 0;
  double friction = 0;
  std::string placement;  // "open", or the wall it leans on: "wall +x", "wall -y", ...
};

// @throws std::invalid_argument when a range is empty or inverted, or a box of the
//         largest size cannot fit in the bin.
EpisodeSpec sample_episode(uint64_t seed, const EpisodeRanges& ranges = {}, const planners::BinInside& bin = planners::default_scene().bin);

// The ranges by the names the sim component's parameters and the variation files
// (bringup/params/variations/) give them, each [min, max].
struct RangeParameter {
  const char* name;
  Range EpisodeRanges::*range;
};
inline constexpr std::array<RangeParameter, 5> kRangeParameters{{{"box_size_x", &EpisodeRanges::size_x},
                                                                 {"box_size_y", &EpisodeRanges::size_y},
                                                                 {"box_size_z", &EpisodeRanges::size_z},
                                                                 {"density", &EpisodeRanges::density},
                                                                 {"friction", &EpisodeRanges::friction}}};

// A variation file's ranges, the defaults where it names none ("" is the defaults).
// @throws std::runtime_error when the file cannot be read or a range is not [min, max].
EpisodeRanges load_episode_ranges(const std::string& file);

}  // namespace exg::sim
