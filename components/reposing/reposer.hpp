// The one contract every reposer keeps (the OMPL habit: one interface, one test
// suite, many planners): given perception's box, the goal pose the pose reasoner
// chose and the arm's joints, propose the next push. Plain C++, no DDS: the
// components serve any Reposer through reposing::ReposerComponent
// (reposer_component.hpp), and tests/components/reposing/reposer_contract_test.cpp
// holds every reposer to the contract.
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace exg::reposing {

// What a reposer is asked. Frames as in the monogram: X_WB is the box B in the world W.
struct ReposeProblem {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // the fitted box
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();      // full edge lengths (m)
  std::vector<float> surface;                              // completed surface points, world, x y z ...
  std::vector<float> surface_normals;                      // their outward normals, one per point
  double floor_z = 0;                                      // the support plane the box rests on
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  // the goal pose G of the box
  std::array<double, 7> joints{};                          // the arm now (rad)
  int step = 0;                                            // 0 for an episode's first push
  double push_speed_mps = 0.05;                            // how the executive will carry the push out
  double push_standoff_m = 0.05;                           // the approach's pre-contact distance
  uint64_t rng_seed = 0;  // seeds the decision's random draws: the same problem, the same proposal
};

// A push, in the world frame: where the hand touches the box, the box's outward
// normal there, and the hand's motion from the contact.
struct Push {
  Eigen::Vector3d contact = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d motion = Eigen::Vector3d::Zero();  // m
};

struct ReposeProposal {
  bool found = false;
  Push push;                 // when found
  std::string why_not;       // when not
  double goal_flow_now = 0;  // m, the box against the goal before the push
  // m, after the push by the reposer's own model of the world; NaN for a reposer
  // without one (a policy).
  double predicted_goal_flow = std::numeric_limits<double>::quiet_NaN();
  int candidates = 0;        // what the decision tried: model rollouts, or pushes checked
  std::string summary;       // how the decision went, for the log
};

class Reposer {
 public:
  virtual ~Reposer() = default;
  // The next push for `problem`, or found = false and why not.
  // @throws std::invalid_argument for a problem require_valid refuses.
  virtual ReposeProposal propose(const ReposeProblem& problem) = 0;
};

// @throws std::invalid_argument naming what is wrong: a box pose or goal that is not
// finite, a size that is not positive, no surface points or not a normal for each,
// joints that are not finite, a push speed that is not positive or a negative standoff.
void require_valid(const ReposeProblem& problem);

}  // namespace exg::reposing
