#include "planners/scene_facts.hpp"

#include <cmath>
#include <stdexcept>

namespace exg::planners {
namespace {

const StaticGeom& named(const std::vector<StaticGeom>& statics, const std::string& name) {
  for (const auto& s : statics)
    if (s.name == name) return s;
  throw std::runtime_error("the scene has no geom \"" + name + "\" (the bin's geoms: bin_floor, bin_wall_px, ...)");
}

// To the micrometre, as the MJCF writes it: the sums above leave a few ulps, and an
// episode sampled in the bin should not move by them.
double micrometres(double x) { return std::round(x * 1e6) / 1e6; }

}  // namespace

SceneFacts scene_facts(const std::vector<StaticGeom>& statics) {
  const StaticGeom& floor = named(statics, "bin_floor");
  const StaticGeom& px = named(statics, "bin_wall_px");
  const StaticGeom& nx = named(statics, "bin_wall_nx");
  const StaticGeom& py = named(statics, "bin_wall_py");
  const StaticGeom& ny = named(statics, "bin_wall_ny");
  // The bin stands upright and its geoms are boxes: each size is a half extent
  // along a world axis.
  const double x_hi = px.pose.translation().x() - px.size[0], x_lo = nx.pose.translation().x() + nx.size[0];
  const double y_hi = py.pose.translation().y() - py.size[1], y_lo = ny.pose.translation().y() + ny.size[1];
  SceneFacts f{};
  f.bin.center_x = micrometres((x_hi + x_lo) / 2);
  f.bin.center_y = micrometres((y_hi + y_lo) / 2);
  f.bin.half_x = micrometres((x_hi - x_lo) / 2);
  f.bin.half_y = micrometres((y_hi - y_lo) / 2);
  f.bin.floor_z = micrometres(floor.pose.translation().z() + floor.size[2]);
  f.bin.wall_top_z = micrometres(px.pose.translation().z() + px.size[2]);
  return f;
}

SceneFacts load_scene_facts(const std::string& scene_xml) { return scene_facts(load_scene_statics(scene_xml)); }

const SceneFacts& default_scene() {
  static const SceneFacts shipped = load_scene_facts();
  return shipped;
}

}  // namespace exg::planners
