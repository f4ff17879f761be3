// Points and outward normals on the faces of an axis-aligned box on the floor, as a
// camera above sees it (top and four sides, no bottom), every 4 mm.
#pragma once
#include <vector>

#include <Eigen/Core>

namespace exg::testing {

inline void box_faces(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, std::vector<float>& xyz,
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

}  // namespace exg::testing
