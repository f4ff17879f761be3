#include "components/reposing/reposer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace exg::reposing {

void require_valid(const ReposeProblem& p) {
  auto fail = [](const std::string& why) { throw std::invalid_argument(why); };
  if (!p.X_WB.matrix().allFinite() || !p.box_size.allFinite() || !(p.box_size.minCoeff() > 0))
    fail("the object's box must have a finite pose and a positive size");
  if (!p.X_WG.matrix().allFinite()) fail("the goal pose is not finite");
  if (p.surface.empty() || p.surface.size() % 3 != 0) fail("the object has no completed surface points");
  if (p.surface_normals.size() != p.surface.size())
    fail("the object's completed surface needs a normal per point (" + std::to_string(p.surface.size() / 3) +
         " points, " + std::to_string(p.surface_normals.size() / 3) + " normals)");
  if (!std::all_of(p.joints.begin(), p.joints.end(), [](double q) { return std::isfinite(q); }))
    fail("the arm's joints are not finite");
  if (!(p.push_speed_mps > 0) || !(p.push_standoff_m >= 0))
    fail("push_speed must be positive and push_standoff non-negative");
}

}  // namespace exg::reposing
