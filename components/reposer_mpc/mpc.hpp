// The model-predictive reposer: the cross-entropy method over HACMan actions (a
// contact point on the completed object surface and a 3-D push), each candidate
// rolled out in the internal model and scored by the goal flow of the box's
// predicted pose; the best candidates are then checked for an approach the arm can
// reach without collision. Bounded by a number of rollouts (the default: the same
// inputs and seed give the same decision on any load and any number of threads) or,
// for a real robot, by a wall-clock budget; on several threads (one MjData each over
// one MjModel). No DDS.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "components/reposer_mpc/internal_model.hpp"
#include "components/reposing/goal_flow.hpp"
#include "planners/scene_facts.hpp"

namespace exg::reposer_mpc {

struct MpcParams {
  int max_rollouts = 96;        // rollouts per decision (0: the time budget alone)
  double time_budget_s = 0;     // wall clock per decision, reachability checks included (0: none,
                                // the decision is bounded by counts and repeatable)
  int threads = 0;              // 0: one per core
  int samples = 32;             // candidates per CEM iteration
  int elites = 6;               // kept to shape the next iteration
  // Pushes per candidate; only the first is executed. The later ones start from where
  // the rollout left the box, their contacts on it, their motions as drawn for the box
  // as it lies now, and neither the clear check nor the reach check asks about them.
  int horizon = 1;
  double min_push_m = 0.03;
  double max_push_m = 0.25;
  double reach_share = 0.1;     // of the budget kept for the reachability checks
  int max_reach_checks = 12;
  int surface_points = 300;     // contact candidates drawn from the completed surface
  // Score the goal's resting pose wherever on the floor the box ends up: a box standing
  // on the goal face is as graspable a few centimetres to the side, and pushing it
  // there first (to a wall, say) should not count against an action.
  bool goal_anywhere = true;
  // A push that leaves the box where a grasp fits ends the re-posing (the executive
  // grasps as soon as it can), so such an end is worth this much goal flow: with the
  // goal flow alone a box stood up pressed against a wall scores as the goal reached,
  // though neither finger fits between box and wall.
  double graspable_bonus_m = 0.25;
  // A push the model's hand gives up on (the arm would report it blocked) costs a step
  // for what little it moved: this much goal flow on top of where it left the box.
  double blocked_penalty_m = 0.05;
  // Robustness to the physics perception cannot see. The search runs in the first
  // model; the best `robust_candidates` it found are then rolled out again in every
  // other model of the ensemble (other frictions and masses), and ranked by this
  // quantile of their costs over all the models (1: the worst case, 0.5: the median).
  // With the worst case, one is rolled out again only once it could come next (its
  // robust cost is at least its nominal one): the same ranking in fewer rollouts.
  // With one model, the nominal cost alone.
  int robust_candidates = 12;
  double robust_quantile = 1.0;
  uint64_t seed = 1;
  RolloutOptions rollout;
  // Keep every single-push rollout in Decision::tried (for training from the search's
  // own trials); only with horizon 1.
  bool keep_tried = false;
};

// The object as perception sees it.
struct ObjectView {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // fitted box
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::vector<float> surface;          // completed surface points, world, x y z ...
  std::vector<float> surface_normals;  // their outward normals
  double floor_z = planners::default_scene().bin.floor_z;  // the support plane it rests on (perception measures it)
  // The bin it lies in: a box pushed out over a wall lands on the table, a centimetre
  // below the bin's floor, where perception no longer looks for it.
  planners::BinInside bin = planners::default_scene().bin;
};

// Empty when the arm can carry out `action`'s approach, contact and push, else why not.
// Costly (a motion plan): asked of the best candidates only.
using ReachCheck = std::function<std::string(const PushAction& action)>;
// True when the hand alone is clear of the scene at the action's approach and contact.
// Cheap: asked of every sample, so no rollout is spent on a push the hand cannot start.
using ClearCheck = std::function<bool(const PushAction& action)>;
// True when the box resting at `rest` could be grasped there. Asked of every rollout's
// end on the thread that rolled it out: it must be safe on several threads at once.
using GraspCheck = std::function<bool(const Eigen::Isometry3d& rest)>;

// A push the search rolled out and where it left the box.
struct Tried {
  PushAction action;
  Eigen::Isometry3d rest = Eigen::Isometry3d::Identity();
  bool graspable = false;  // a grasp fits it there (asked only with a GraspCheck)
  bool blocked = false;    // the model's hand gave up on it
};

struct Decision {
  bool found = false;
  PushAction action;
  std::string why_not;            // when not found
  double goal_flow_now = 0;       // m
  double predicted_goal_flow = 0; // m, after the whole candidate sequence in the model
  double predicted_first_goal_flow = 0;  // m, after its first push (the one to make)
  // With a horizon over 1: the chosen sequence's second push, where the model (the first
  // of the ensemble) left the box after the first, `then_from`.
  std::optional<PushAction> then;
  Eigen::Isometry3d then_from = Eigen::Isometry3d::Identity();
  bool predicted_graspable = false;  // the box ends where a grasp fits, in the model
  bool predicted_blocked = false;    // the arm would give up on a push of the chosen sequence, in the model
  double predicted_cost = 0;         // the chosen candidate's cost (robust over the ensemble)
  double nominal_cost = 0;           // its cost in the first model alone
  int rollouts = 0;
  int iterations = 0;
  int reach_rejected = 0;
  int clear_rejected = 0;         // samples drawn again because the hand would hit the scene
  int graspable_ends = 0;         // rollouts that left the box where a grasp fits
  int blocked_rollouts = 0;       // rollouts whose hand gave up
  int robust_rollouts = 0;        // of `rollouts`, those re-scoring the best in the other models
  double seconds = 0;
  std::vector<Tried> tried;       // with MpcParams::keep_tried
};

// The cost of a candidate's predicted final pose: its goal flow (with the goal moved
// over the floor to the predicted position when `goal_anywhere`), less
// `graspable_bonus_m` where `graspable` finds a grasp there, plus `blocked_penalty_m`
// when the hand gave up on the way, plus a metre when the box no longer rests on the
// floor (pushed over a wall or perched on its rim).
//
// `models` is the ensemble: the search runs in models[0], the nominal physics; the
// others re-score its best candidates (MpcParams::robust_*). All share the box's size.
// @throws std::invalid_argument when `models` is empty or holds a null.
Decision decide(const std::vector<const InternalModel*>& models, const ObjectView& object,
                const Eigen::Isometry3d& goal, const ReachCheck& reachable, const MpcParams& params,
                const ClearCheck& clear = nullptr, const GraspCheck& graspable = nullptr);
// One model: the nominal cost alone.
Decision decide(const InternalModel& model, const ObjectView& object, const Eigen::Isometry3d& goal,
                const ReachCheck& reachable, const MpcParams& params, const ClearCheck& clear = nullptr,
                const GraspCheck& graspable = nullptr);

// decide() without the search: `pushes` (e.g. a policy's best) are rolled out once each
// in models[0] (those the hand cannot start, by `clear`, are skipped), the best
// `params.robust_candidates` re-scored in the other models, and the best the arm can
// reach is the decision. Its rollouts: one per push rolled out, plus the re-scoring;
// max_rollouts, samples, elites and horizon do not apply.
// @throws std::invalid_argument when `models` is empty or holds a null.
Decision decide_among(const std::vector<const InternalModel*>& models, const ObjectView& object,
                      const Eigen::Isometry3d& goal, const std::vector<PushAction>& pushes,
                      const ReachCheck& reachable, const MpcParams& params, const ClearCheck& clear = nullptr,
                      const GraspCheck& graspable = nullptr);

// decide() with a head start: `pushes` (e.g. a policy's best, each one the hand can
// start: they are not checked again) are the search's first batch, and the
// cross-entropy search goes on from the best of them, over the whole surface, to
// max_rollouts in all; `clear` checks the search's own samples.
// @throws std::invalid_argument when `models` is empty or holds a null.
Decision decide_from(const std::vector<const InternalModel*>& models, const ObjectView& object,
                     const Eigen::Isometry3d& goal, const std::vector<PushAction>& pushes,
                     const ReachCheck& reachable, const MpcParams& params, const ClearCheck& clear = nullptr,
                     const GraspCheck& graspable = nullptr);

// One push priced in each of `models` as decide() prices its candidates (no reach
// check), and the ensemble's cost of it.
struct PushScore {
  std::vector<double> costs;  // one per model, in order
  double robust = 0;          // robust_cost(costs, params.robust_quantile)
};
PushScore score_push(const std::vector<const InternalModel*>& models, const ObjectView& object,
                     const Eigen::Isometry3d& goal, const PushAction& push, const MpcParams& params,
                     const GraspCheck& graspable = nullptr);

// Two pushes the arm would make alike: contacts within 2 cm, motions within 3 cm. A
// decision checks no push like one found unreachable; reposer_guided makes none like one
// that left the box where it was.
bool alike(const PushAction& a, const PushAction& b);

// The ensemble's cost of one candidate from its cost in each model: the value at
// `quantile` of the sorted costs (1: the largest; between two, the nearer above).
// @throws std::invalid_argument for no costs or a quantile outside [0, 1].
double robust_cost(std::vector<double> costs, double quantile);

}  // namespace exg::reposer_mpc
