#include "planners/scene_statics.hpp"

#include <stdexcept>

#include <mujoco/mujoco.h>

namespace exg::planners {

std::vector<StaticGeom> load_scene_statics(const std::string& scene_xml) {
  char error[1024] = "";
  mjModel* m = mj_loadXML(scene_xml.c_str(), nullptr, error, sizeof error);
  if (!m) throw std::runtime_error("cannot load " + scene_xml + ": " + error);
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);
  const int link0 = mj_name2id(m, mjOBJ_BODY, "link0");
  const int box = mj_name2id(m, mjOBJ_BODY, "box");
  std::vector<StaticGeom> out;
  for (int g = 0; g < m->ngeom; ++g) {
    const int body = m->geom_bodyid[g];
    if (m->body_rootid[body] == link0 || body == box) continue;
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;
    StaticGeom s;
    const char* n = mj_id2name(m, mjOBJ_GEOM, g);
    s.name = n ? n : "geom" + std::to_string(g);
    s.type = m->geom_type[g];
    for (int i = 0; i < 3; ++i) s.size[i] = m->geom_size[3 * g + i];
    for (int r = 0; r < 3; ++r) {
      s.pose.translation()(r) = d->geom_xpos[3 * g + r];
      for (int c = 0; c < 3; ++c) s.pose.linear()(r, c) = d->geom_xmat[9 * g + 3 * r + c];
    }
    out.push_back(s);
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  return out;
}

}  // namespace exg::planners
