#include "components/reposer_mpc/mpc_reposer.hpp"

#include <algorithm>
#include <future>
#include <memory>
#include <stdexcept>
#include <thread>

#include <spdlog/fmt/fmt.h>

#include "components/reposer_mpc/reachability.hpp"
#include "components/reposing/goal_flow.hpp"
#include "components/reposing/seeds.hpp"
#include "planners/primitives.hpp"

namespace exg::reposer_mpc {

namespace {

// m of goal flow under which a push left the box where it was: perception's jitter.
constexpr double kUnmoved = 0.005;

// How far the box moved through a push (goal flow between before and after).
double box_moved(const PushOutcome& o) {
  const reposing::ObjectPoints points = reposing::object_points(o.before.surface, o.before.pose);
  return reposing::goal_flow(points, o.before.pose, reposing::align_axes(o.after, o.after_size, o.before.size));
}

// `kept`, or `other` where `take`, counting the rollouts and seconds of both: a decision
// made of two reports all it cost.
Decision either(Decision kept, Decision other, bool take) {
  Decision& out = take ? other : kept;
  out.rollouts = kept.rollouts + other.rollouts;
  out.seconds = kept.seconds + other.seconds;
  return out;
}

}  // namespace

MpcReposer::MpcReposer(const std::string& scene_xml, const NominalPhysics& physics,
                       const planners::GripperFacts& gripper)
    : physics_(physics),
      statics_(planners::load_scene_statics(scene_xml)),
      bin_(planners::scene_facts(statics_).bin),
      models_(gripper, scene_xml),
      grasp_sampler_{.gripper = gripper},
      grasp_models_(gripper, scene_xml, static_cast<int>(std::thread::hardware_concurrency())),
      hand_(models_.hand.at(Eigen::Isometry3d::Identity(), 0.0)),
      hand_and_wrist_(hand_) {
  for (auto& s : models_.hand.wrist_at(Eigen::Isometry3d::Identity())) hand_and_wrist_.push_back(std::move(s));
}

reposing::ReposeProposal MpcReposer::propose(const reposing::ReposeProblem& problem) {
  reposing::require_valid(problem);
  MpcParams p = params;
  if (!guide && p.max_rollouts <= 0 && p.time_budget_s <= 0)
    throw std::invalid_argument("rollouts and time_budget_s are both 0: a decision needs one of them");
  p.seed = reposing::mix_seed(params.seed, problem.rng_seed);
  p.rollout.speed_mps = problem.push_speed_mps * rollout_speedup;  // 1: the push as the executive will carry it out
  const ObjectView view{problem.X_WB, problem.box_size, problem.surface, problem.surface_normals, problem.floor_z, bin_};
  const PushChecks checks = push_checks(models_, problem);
  // The guide's pushes on another core while this one makes the models and learns from
  // the last push: only the guide checks pushes against the scene (models_) until they
  // are in.
  std::future<std::vector<PushAction>> guided;
  if (guide) guided = std::async(std::launch::async, [&] { return guide(problem, checks.clear); });
  std::vector<std::unique_ptr<InternalModel>> ensemble;
  const auto& hand = model_wrist ? hand_and_wrist_ : hand_;
  ensemble.push_back(std::make_unique<InternalModel>(statics_, hand, view.size, physics_, timestep_s, friction_cone));
  for (const auto& v : variants) {
    NominalPhysics other = physics_;
    other.friction = v.friction;
    other.density = v.density;
    ensemble.push_back(std::make_unique<InternalModel>(*ensemble.front(), other));
  }
  std::vector<const InternalModel*> all;
  for (const auto& m : ensemble) all.push_back(m.get());
  std::vector<const InternalModel*> models = all;
  const std::optional<PushOutcome> outcome = last_outcome(problem);
  const bool moved = outcome && box_moved(*outcome) >= kUnmoved;
  std::string belief;
  if (belief_sigma_m > 0) {
    learn_from(problem, moved ? &*outcome : nullptr, all, p.rollout);
    models.clear();
    for (std::size_t i : belief_->plausible(belief_share)) models.push_back(all[i]);
    belief = ", belief";
    for (double w : belief_->weights()) belief += fmt::format(" {:.2f}", w);
  }
  ReachCheck reachable = checks.reachable;
  // A new episode, a step missed or a box that moved: nothing was tried on it as it
  // lies now. (A step that proposed nothing moved nothing.)
  if (problem.step == 0 || problem.step != last_step_ + 1 || moved)
    unmoved_.clear();
  else if (outcome)
    unmoved_.push_back(outcome->push);
  if (skip_unmoved_repeat && !unmoved_.empty()) {
    reachable = [tried = unmoved_, reach = checks.reachable](const PushAction& a) {
      for (const PushAction& t : tried)
        if (alike(a, t)) return std::string("it was made on the box as it lies and left it where it was");
      return reach(a);
    };
  }
  std::vector<PushAction> pushes = guide ? guided.get() : std::vector<PushAction>{};
  // The plan the last step chose: its second push is one more candidate.
  std::optional<PushAction> carried;
  if (planned_ && problem.step > 0 && problem.step == last_step_ + 1) {
    carried = carry_over(planned_->push, planned_->from, planned_->size, problem);
    if (!checks.clear(*carried)) carried.reset();
  }
  planned_.reset();
  const GraspCheck graspable =
      p.graspable_bonus_m > 0 ? grasp_check(grasp_models_, view.size, grasp_sampler_) : nullptr;
  Decision d;
  std::string fallback;
  if (!guide) {
    d = decide(models, view, problem.X_WG, reachable, p, checks.clear, graspable);
    if (carried) {  // priced as the search prices its best, ensemble and reach check alike
      const Decision plan = decide_among(models, view, problem.X_WG, {*carried}, reachable, p, nullptr, graspable);
      d = either(d, plan, plan.found && (!d.found || plan.predicted_cost < d.predicted_cost));
    }
  } else {
    // The guide checks its pushes itself (it must give `candidates` the hand can start);
    // a search that goes on from them checks its own samples.
    if (carried) pushes.push_back(*carried);
    d = guide_starts_search
            ? decide_from(models, view, problem.X_WG, pushes, reachable, p, checks.clear, graspable)
            : decide_among(models, view, problem.X_WG, pushes, reachable, p, nullptr, graspable);
    if (!d.found && !guide_starts_search && fallback_rollouts > 0) {
      MpcParams search = p;
      search.max_rollouts = fallback_rollouts;
      fallback = fmt::format("; searched, the guide's pushes failing ({})", d.why_not);
      d = either(d, decide(models, view, problem.X_WG, reachable, search, checks.clear, graspable), true);
    }
  }
  // One push that gets nowhere, after a step that got nowhere: plans of two.
  const bool stuck = problem.step > 0 && problem.step == last_step_ + 1 && d.goal_flow_now > last_flow_now_ - kUnmoved;
  if (two_push_rollouts > 0 && stuck && p.horizon == 1 && !(guide && guide_starts_search) && d.found &&
      !d.predicted_graspable && d.predicted_cost > d.goal_flow_now - kUnmoved) {
    MpcParams plan = p;
    plan.max_rollouts = two_push_rollouts;
    plan.horizon = 2;
    if (p.time_budget_s > 0) plan.time_budget_s = std::max(0.01, p.time_budget_s - d.seconds);  // what is left of it
    Decision two = decide(models, view, problem.X_WG, reachable, plan, checks.clear, graspable);
    const bool nearer = two.found && two.predicted_cost < std::min(d.predicted_cost, d.goal_flow_now) - kUnmoved;
    fallback += !two.found ? "; two-push plans: " + two.why_not
                           : fmt::format("; two-push plans {} (cost {:.3f} m after both, {:.3f} m after the first)",
                                         nearer ? "chosen" : "no nearer", two.predicted_cost,
                                         two.predicted_first_goal_flow);
    d = either(d, two, nearer);
    if (nearer && d.then) planned_ = Planned{*d.then, d.then_from, view.size};
  }
  if (carried && d.found && (d.action.contact - carried->contact).norm() < 1e-9 &&
      (d.action.motion - carried->motion).norm() < 1e-9)
    fallback += "; the last plan's second push";
  last_step_ = problem.step;
  last_flow_now_ = d.goal_flow_now;
  last_push_.reset();
  if (d.found) last_push_ = PushOutcome{view, d.action};
  reposing::ReposeProposal out;
  out.found = d.found;
  out.push = d.action;
  out.why_not = d.why_not;
  out.goal_flow_now = d.goal_flow_now;
  out.predicted_goal_flow = d.predicted_first_goal_flow;  // after the push proposed, not a plan's second
  out.candidates = d.rollouts;
  out.summary = fmt::format(
      "goal flow {:.3f} m -> {:.3f} m predicted{}{}, cost {:.3f} m ({:.3f} nominal) ({} rollouts, {} re-scoring in {} "
      "other models, {} graspable, {} blocked, {} iterations{}){}",
      d.goal_flow_now, d.predicted_goal_flow, d.predicted_graspable ? ", graspable" : "",
      d.predicted_blocked ? ", blocked" : "", d.predicted_cost, d.nominal_cost, d.rollouts, d.robust_rollouts,
      models.size() - 1, d.graspable_ends, d.blocked_rollouts, d.iterations, belief, fallback);
  return out;
}

PushAction carry_over(const PushAction& push, const Eigen::Isometry3d& from, const Eigen::Vector3d& size,
                      const reposing::ReposeProblem& problem) {
  Eigen::Isometry3d seen = reposing::align_axes(problem.X_WB, problem.box_size, size);
  seen = reposing::nearest_goal(reposing::object_points(problem.surface, seen), from, seen);
  const Eigen::Isometry3d moved = seen * from.inverse();
  PushAction p = push;
  p.contact = moved * push.contact;
  p.normal = moved.linear() * push.normal;
  // Its turn about the vertical (the twist of the quaternion's swing-twist split), which
  // stays defined however the box tilted.
  const Eigen::Quaterniond q(moved.linear());
  p.motion = Eigen::AngleAxisd(2 * std::atan2(q.z(), q.w()), Eigen::Vector3d::UnitZ()) * push.motion;
  p.motion = planners::motion_above_floor(p.contact, p.motion);  // as every sampled push's
  return p;
}

std::optional<PushOutcome> MpcReposer::last_outcome(const reposing::ReposeProblem& problem) const {
  if (!last_push_ || problem.step != last_step_ + 1) return std::nullopt;
  PushOutcome o = *last_push_;
  o.after = problem.X_WB;
  o.after_size = problem.box_size;
  o.before.pose = reposing::align_axes(o.before.pose, o.before.size, problem.box_size, &o.before.size);
  return o;
}

void MpcReposer::learn_from(const reposing::ReposeProblem& problem, const PushOutcome* moved,
                            const std::vector<const InternalModel*>& models, const RolloutOptions& options) {
  if (!belief_ || belief_->weights().size() != models.size() || belief_->sigma_m() != belief_sigma_m)
    belief_.emplace(models.size(), belief_sigma_m);
  if (problem.step == 0) belief_->reset();
  if (moved) belief_->update(replay_errors(models, *moved, options));
}

}  // namespace exg::reposer_mpc
