#include "components/grasping/planar.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace exg::grasping {

std::vector<PlanarGrasp> detect_planar_grasps(const std::vector<float>& xyz, const std::vector<float>& normals,
                                              double floor_z, const PlanarParams& p) {
  if (xyz.size() != normals.size() || xyz.size() % 3 != 0)
    throw std::invalid_argument("points and normals must have the same number of x y z triples");
  const std::size_t n = xyz.size() / 3;
  std::vector<PlanarGrasp> out;
  if (n == 0) return out;
  auto P = [&](std::size_t i) { return Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]); };
  auto N = [&](std::size_t i) { return Eigen::Vector3d(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]); };
  const double cos_cone = std::cos(std::atan(p.friction));
  const double half_w = p.gripper.pad_width_m / 2;
  std::mt19937_64 rng(p.seed);

  for (int c = 0; c < p.centres; ++c) {
    const Eigen::Vector3d centre_pt = P(rng() % n);
    for (int k = 0; k < p.angles; ++k) {
      const double angle = M_PI * k / p.angles;
      const Eigen::Vector3d a(std::cos(angle), std::sin(angle), 0), side(-a.y(), a.x(), 0);
      // Points in the jaws' slab, with their coordinate along the closing direction.
      double top = -1e9;
      std::vector<std::pair<double, std::size_t>> slab;
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d d = P(i) - centre_pt;
        if (std::abs(d.dot(side)) > half_w) continue;
        slab.emplace_back(d.dot(a), i);
        top = std::max(top, P(i).z());
      }
      if (slab.size() < 4) continue;
      // Fingertips `depth` below the top of what lies between the jaws, above the table.
      const double tip_z = std::max(top - p.depth_m, floor_z + p.table_clearance_m);
      const double depth = top - tip_z;
      // Contacts: the outermost points between the fingertips and the top.
      double lo = 1e9, hi = -1e9;
      for (const auto& [s, i] : slab) {
        if (P(i).z() < tip_z) continue;
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
      if (lo >= hi) continue;
      const double width = hi - lo;
      if (width > p.gripper.stroke_m - p.width_margin_m) continue;  // does not fit between the jaws
      // Room for the fingers to descend just outside the contacts (nothing above the tips).
      bool blocked = false;
      for (const auto& [s, i] : slab) {
        if (P(i).z() < tip_z) continue;
        if ((s < lo && s > lo - p.gripper.pad_thickness_m) || (s > hi && s < hi + p.gripper.pad_thickness_m)) {
          blocked = true;
          break;
        }
      }
      if (blocked) continue;
      // Friction cones: each contact normal must face its jaw within atan(mu). Use the
      // mean normal of the points near each contact.
      auto mean_normal = [&](double s0) {
        Eigen::Vector3d m = Eigen::Vector3d::Zero();
        for (const auto& [s, i] : slab)
          if (std::abs(s - s0) < 0.004 && P(i).z() >= tip_z) m += N(i);
        return m.norm() > 0 ? Eigen::Vector3d(m.normalized()) : m;
      };
      const double c1 = mean_normal(lo).dot(-a), c2 = mean_normal(hi).dot(a);
      if (c1 < cos_cone || c2 < cos_cone) continue;
      PlanarGrasp g;
      g.angle = angle;
      g.depth = depth;
      g.width = width;
      g.centre = centre_pt + a * ((lo + hi) / 2);
      g.centre.z() = tip_z;
      g.score = std::min(c1, c2);
      out.push_back(g);
    }
  }
  std::sort(out.begin(), out.end(), [](const PlanarGrasp& x, const PlanarGrasp& y) { return x.score > y.score; });
  return out;
}

}  // namespace exg::grasping
