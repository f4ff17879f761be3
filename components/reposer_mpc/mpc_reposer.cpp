#include "components/reposer_mpc/mpc_reposer.hpp"

#include <memory>
#include <stdexcept>

#include <spdlog/fmt/fmt.h>

#include "components/reposer_mpc/reachability.hpp"
#include "components/reposing/seeds.hpp"

namespace exg::reposer_mpc {

MpcReposer::MpcReposer(const std::string& scene_xml, const NominalPhysics& physics,
                       const planners::GripperFacts& gripper)
    : physics_(physics),
      statics_(planners::load_scene_statics(scene_xml)),
      models_(gripper, scene_xml),
      grasp_sampler_{.gripper = gripper},
      grasp_world_(scene_xml),
      hand_(models_.hand.at(Eigen::Isometry3d::Identity(), 0.0)) {}

reposing::ReposeProposal MpcReposer::propose(const reposing::ReposeProblem& problem) {
  reposing::require_valid(problem);
  MpcParams p = params;
  if (p.max_rollouts <= 0 && p.time_budget_s <= 0)
    throw std::invalid_argument("rollouts and time_budget_s are both 0: a decision needs one of them");
  p.seed = reposing::mix_seed(params.seed, problem.rng_seed);
  p.rollout.speed_mps = problem.push_speed_mps;  // the push as the executive will carry it out
  const ObjectView view{problem.X_WB, problem.box_size, problem.surface, problem.surface_normals, problem.floor_z};
  std::vector<std::unique_ptr<InternalModel>> ensemble;
  ensemble.push_back(std::make_unique<InternalModel>(statics_, hand_, view.size, physics_, timestep_s));
  for (const auto& v : variants) ensemble.push_back(std::make_unique<InternalModel>(statics_, hand_, view.size, v, timestep_s));
  std::vector<const InternalModel*> models;
  for (const auto& m : ensemble) models.push_back(m.get());
  const PushChecks checks = push_checks(models_, problem);
  const Decision d = decide(models, view, problem.X_WG, checks.reachable, p, checks.clear,
                            p.graspable_bonus_m > 0 ? grasp_check(models_.hand, grasp_world_, view.size, grasp_sampler_) : nullptr);
  reposing::ReposeProposal out;
  out.found = d.found;
  out.push = d.action;
  out.why_not = d.why_not;
  out.goal_flow_now = d.goal_flow_now;
  out.predicted_goal_flow = d.predicted_goal_flow;
  out.candidates = d.rollouts;
  out.summary = fmt::format(
      "goal flow {:.3f} m -> {:.3f} m predicted{}{}, cost {:.3f} m ({:.3f} nominal) ({} rollouts, {} re-scoring in {} "
      "other models, {} graspable, {} blocked, {} iterations)",
      d.goal_flow_now, d.predicted_goal_flow, d.predicted_graspable ? ", graspable" : "",
      d.predicted_blocked ? ", blocked" : "", d.predicted_cost, d.nominal_cost, d.rollouts, d.robust_rollouts,
      variants.size(), d.graspable_ends, d.blocked_rollouts, d.iterations);
  return out;
}

}  // namespace exg::reposer_mpc
