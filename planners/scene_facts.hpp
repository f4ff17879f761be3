// The scene's facts that parts other than the planners need, from models/scene.xml
// through load_scene_statics: where the bin's inside is. The sim samples episodes
// in it, perception crops to it, the pose reasoner and training keep poses inside it.
#pragma once
#include <string>
#include <vector>

#include "planners/scene_statics.hpp"

namespace exg::planners {

struct BinInside {  // world frame
  double center_x, center_y;
  double half_x, half_y;  // from the centre to each wall's inner face
  double floor_z;         // top of the floor
  double wall_top_z;
};

struct SceneFacts {
  BinInside bin;
};

inline constexpr const char* kSceneFile = EXG_SOURCE_DIR "/models/scene.xml";

// From the bin's geoms: "bin_floor" and the walls "bin_wall_px", "_nx", "_py", "_ny".
// @throws std::runtime_error when one is missing.
SceneFacts scene_facts(const std::vector<StaticGeom>& statics);
// @throws std::runtime_error when the scene cannot be loaded or lacks the bin.
SceneFacts load_scene_facts(const std::string& scene_xml = kSceneFile);

// The shipped scene (kSceneFile), loaded once: the default of every parameter struct
// that holds scene facts.
const SceneFacts& default_scene();

}  // namespace exg::planners
