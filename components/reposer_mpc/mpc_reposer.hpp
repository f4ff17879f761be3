// reposer_mpc as a reposing::Reposer: the scene, the hand and the nominal physics
// loaded once, then a decision (mpc.hpp's decide) per problem, checked by the arm's
// very plan (reachability.hpp). No DDS.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "components/grasping/antipodal.hpp"
#include "components/reposer_mpc/mpc.hpp"
#include "components/reposer_mpc/physics_belief.hpp"
#include "components/reposer_mpc/reachability.hpp"
#include "components/reposing/reposer.hpp"

namespace exg::reposer_mpc {

// `push`, planned for the box at `from` (its axes in the order of `size`'s), moved with
// the box to where perception sees it in `problem`: its contact and normal rigidly, its
// motion turned about the vertical alone (drawn against the floor, which does not turn)
// and kept from taking the fingertips below the floor. Of the fitted box's symmetric
// poses, the one nearest `from` is the box moved.
PushAction carry_over(const PushAction& push, const Eigen::Isometry3d& from, const Eigen::Vector3d& size,
                      const reposing::ReposeProblem& problem);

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
  // The model's friction cone (InternalModel): the sim's elliptic, or pyramidal, which
  // steps a pushed box in about 0.7 times the time.
  mjtCone friction_cone = mjCONE_ELLIPTIC;
  // The model's hand pushes and retreats this many times faster than the executive
  // will (1: as executed). Most of a rollout's cost is the sim time of its push.
  double rollout_speedup = 1;
  // The ensemble's other models: the nominal physics with these frictions and
  // densities, pairwise (MpcParams::robust_*; their other fields are the nominal ones).
  // Empty: the nominal model alone.
  std::vector<NominalPhysics> variants;
  // The belief over the ensemble's models (physics_belief.hpp), learnt within an
  // episode from each push against what perception saw next. 0: none, every model
  // always in play. Models less than `belief_share` as likely as the likeliest sit out.
  double belief_sigma_m = 0;
  double belief_share = 0.1;
  // When set, each decision is among the pushes it gives (decide_among: e.g. a policy's
  // best, reposer_guided) instead of the search's. It gives only pushes the hand can
  // start, by `clear`, which it is handed. It runs on a thread of its own while the
  // decision makes its models and learns from the last push, so it must touch nothing
  // of this reposer's but what it is handed.
  std::function<std::vector<PushAction>(const reposing::ReposeProblem&, const ClearCheck& clear)> guide;
  // With a guide: its pushes are the search's first batch and the search goes on from
  // them to params.max_rollouts (decide_from), instead of being all there is.
  bool guide_starts_search = false;
  // With a guide whose pushes are all there is: when none of them can be carried out,
  // a search of this many rollouts (decide) makes the decision instead. The guide's
  // pushes come from the observation alone, so the next step would ask the same of them
  // again. 0: none, the decision finds nothing.
  int fallback_rollouts = 0;
  // When the last step got the box no nearer the goal (by 5 mm of goal flow), and the
  // decided push would leave it no nearer either and where no grasp fits, a search of
  // this many two-push sequences (decide with horizon 2: to a wall, say, then a tip
  // against it) decides instead where it finds a sequence that ends nearer; its first
  // push is made, and at the next step its second push, moved with the box from where
  // the model left it to where perception sees it, is one more candidate, priced in
  // the model as the box lies then (with a guide, among its pushes; without, against
  // the search's best): the plans are searched again only if the decision still gets
  // nowhere.
  // A large box in the open has no one push that stands it up, and the reposer would
  // slide it about for ten steps. Not with a guide whose pushes start a search, nor a
  // horizon of its own. 0: none.
  int two_push_rollouts = 0;
  // A push like one already made on the box as it lies (mpc.hpp's alike) is not
  // proposed again: pushes that left the box where it was (under
  // 5 mm of goal flow: the arm gave up on them, or they slid past) are remembered until
  // the box moves. The observation, and so the best push, would be the same, and the
  // episode would spend its steps on them.
  bool skip_unmoved_repeat = false;
  // The model's hand carries link7, the last arm link, rigid above it, which a box of
  // 0.2-0.3 m tipped up against the fingers can swing its top edge into. Alone it changed
  // nothing measurable (reposer_guided, large_boxes seeds 0-39: 15 of 40 either way).
  bool model_wrist = false;

  reposing::ReposeProposal propose(const reposing::ReposeProblem& problem) override;

 private:
  const NominalPhysics physics_;
  std::vector<StaticGeom> statics_;
  planners::BinInside bin_;  // the scene's, for the rollouts' ends outside it
  grasping::GraspModels models_;
  grasping::AntipodalParams grasp_sampler_;  // of the graspable check: the gripper's stroke and pads
  GraspModelsPool grasp_models_;  // the grasp check's own, one per core: it moves their object
  std::vector<planners::PlacedShape> hand_;
  std::vector<planners::PlacedShape> hand_and_wrist_;  // hand_ and link7 (model_wrist)
  // The belief, and the last push with the box it was chosen for (the step it was
  // chosen at). A reposer swapped in or restarted mid-episode starts from all models
  // alike and remembers no push.
  std::optional<PhysicsBelief> belief_;
  std::optional<PushOutcome> last_push_;
  int last_step_ = -1;
  double last_flow_now_ = -1;  // the goal flow the last step started from (two_push_rollouts)
  std::vector<PushAction> unmoved_;  // pushes made since the box last moved (skip_unmoved_repeat)
  // The second push of the plan the last step chose, and where the model left the box
  // before it (its axes in the order of `size`'s): one more candidate at the next step.
  struct Planned {
    PushAction push;
    Eigen::Isometry3d from;
    Eigen::Vector3d size;
  };
  std::optional<Planned> planned_;
  // The last push and what perception sees now, if it was this episode's previous step;
  // before's pose with its axes in the order of now's (the models are built for it).
  std::optional<PushOutcome> last_outcome(const reposing::ReposeProblem& problem) const;
  // Learns from the last push's outcome, `moved`: null when there was none or the box
  // did not move (which tells nothing: the arm may not have made the push at all, no
  // plan for it, which the request does not say).
  void learn_from(const reposing::ReposeProblem& problem, const PushOutcome* moved,
                  const std::vector<const InternalModel*>& models, const RolloutOptions& options);
};

}  // namespace exg::reposer_mpc
