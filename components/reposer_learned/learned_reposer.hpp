// reposer_learned as a reposing::Reposer: the trained policy scores every object
// point (its first critic's Q of the actor's motion there); the best points in turn
// are checked (or, with a point temperature, points in the order of a draw from
// softmax(Q/T)) as reposer_mpc checks its candidates (the hand clear of the scene,
// then the arm's very plan), and the first that passes is the push. No DDS; torch
// stays inside td3.cpp.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "components/grasping/antipodal.hpp"
#include "components/reposer_learned/observation.hpp"
#include "components/reposer_learned/policy.hpp"
#include "components/reposing/reposer.hpp"

namespace exg::reposer_learned {

class Td3;

struct LearnedSettings {
  int max_checks = 12;            // best-scored points whose push is checked for reachability
  int plan_iterations = 400;      // planner iterations of each reachability check
  uint64_t seed = 1;              // of the observation's point draw (mixed with each problem's rng_seed)
  double point_temperature = 0;   // 0: points in order of Q (HACMan's rule at evaluation); T > 0: softmax(Q / T) draw
};

class LearnedReposer : public reposing::Reposer {
 public:
  // The reach checks move `gripper`'s hand.
  // @throws std::runtime_error when the checkpoint or the scene cannot be loaded.
  LearnedReposer(const std::string& checkpoint, const std::string& scene_xml,
                 const planners::GripperFacts& gripper = planners::default_gripper());
  ~LearnedReposer() override;

  LearnedSettings settings;  // read at each decision

  reposing::ReposeProposal propose(const reposing::ReposeProblem& problem) override;
  // The pushes of the `count` best-scored points that `keep` accepts (all, when empty),
  // best first, each contact at least `spacing_m` from those before it (the best points
  // crowd together); fewer where too few points pass. What reposer_guided rolls out in
  // reposer_mpc's model.
  // @throws std::invalid_argument for a problem require_valid refuses.
  std::vector<reposing::Push> ranked_pushes(const reposing::ReposeProblem& problem, int count, double spacing_m = 0,
                                            const std::function<bool(const reposing::Push&)>& keep = nullptr);

 private:
  struct Ranked;
  // The observation, the policy's scores and the points in the order they are tried.
  Ranked rank(const reposing::ReposeProblem& problem);
  std::unique_ptr<Td3> policy_;
  PolicySettings policy_settings_;
  ScenePoints scene_;
  grasping::GraspModels models_;
};

}  // namespace exg::reposer_learned
