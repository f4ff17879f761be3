// reposer_mpc as a reposing::Reposer: the scene, the hand and the nominal physics
// loaded once, then a decision (mpc.hpp's decide) per problem, checked by the arm's
// very plan (reachability.hpp). No DDS.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "components/grasping/antipodal.hpp"
#include "components/reposer_mpc/mpc.hpp"
#include "components/reposing/reposer.hpp"

namespace exg::reposer_mpc {

class MpcReposer : public reposing::Reposer {
 public:
  // The hand in `models_` is `gripper`'s; the model's pads have `physics.pad_friction`.
  // @throws std::runtime_error when the scene cannot be loaded.
  MpcReposer(const std::string& scene_xml, const NominalPhysics& physics,
             const planners::GripperFacts& gripper = planners::default_gripper());

  // Read at each decision; `params.seed` is mixed with each problem's rng_seed and the
  // rollouts push at the problem's speed.
  MpcParams params;
  double timestep_s = 0.002;  // the model's physics step
  // The ensemble's other models: the nominal physics with these frictions and
  // densities, pairwise (MpcParams::robust_*). Empty: the nominal model alone.
  std::vector<NominalPhysics> variants;

  reposing::ReposeProposal propose(const reposing::ReposeProblem& problem) override;

 private:
  const NominalPhysics physics_;
  std::vector<StaticGeom> statics_;
  grasping::GraspModels models_;
  grasping::AntipodalParams grasp_sampler_;  // of the graspable check: the gripper's stroke and pads
  planners::CollisionWorld grasp_world_;  // the grasp check's own: it moves its object
  std::vector<planners::PlacedShape> hand_;
};

}  // namespace exg::reposer_mpc
