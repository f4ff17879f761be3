#include "components/reposer_learned/learned_reposer.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include <spdlog/fmt/fmt.h>

#include "components/reposer_learned/td3.hpp"
#include "components/reposer_mpc/reachability.hpp"
#include "components/reposing/seeds.hpp"

namespace exg::reposer_learned {

namespace {

std::unique_ptr<Td3> load_policy(const std::string& checkpoint) {
  try {
    return Td3::load(checkpoint);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) +
                             " (train a policy with `exg train`; models/policies/README.md says how)");
  }
}

}  // namespace

LearnedReposer::LearnedReposer(const std::string& checkpoint, const std::string& scene_xml,
                               const planners::GripperFacts& gripper)
    : policy_(load_policy(checkpoint)),
      policy_settings_(policy_settings(policy_->metadata())),
      scene_(sample_scene_points(planners::load_scene_statics(scene_xml))),
      models_(gripper, scene_xml) {}

LearnedReposer::~LearnedReposer() = default;

struct LearnedReposer::Ranked {
  Observation obs;
  PointScores scores;
  std::vector<int> order;
};

LearnedReposer::Ranked LearnedReposer::rank(const reposing::ReposeProblem& problem) {
  reposing::require_valid(problem);
  std::vector<Eigen::Vector3d> surface, normals;
  for (std::size_t i = 0; i + 2 < problem.surface.size(); i += 3) {
    surface.emplace_back(problem.surface[i], problem.surface[i + 1], problem.surface[i + 2]);
    normals.emplace_back(problem.surface_normals[i], problem.surface_normals[i + 1], problem.surface_normals[i + 2]);
  }
  std::mt19937_64 rng(reposing::mix_seed(settings.seed, problem.rng_seed));
  Observation obs =
      make_observation(surface, normals, problem.X_WB, problem.X_WG, scene_, policy_settings_.observation, rng);
  PointScores scores = policy_->evaluate(obs.features, obs.object_points);

  // The best points first; the first whose push the arm can carry out is the action.
  // With a temperature, Q/T plus Gumbel noise sorts them as a draw from softmax(Q/T)
  // without replacement would.
  std::vector<double> key(scores.q.begin(), scores.q.end());
  if (const double t = settings.point_temperature; t > 0) {
    std::uniform_real_distribution<double> unit(1e-12, 1.0);
    for (double& k : key) k = k / t - std::log(-std::log(unit(rng)));
  }
  std::vector<int> order(scores.q.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key[a] > key[b]; });
  return {std::move(obs), std::move(scores), std::move(order)};
}

std::vector<reposing::Push> LearnedReposer::ranked_pushes(const reposing::ReposeProblem& problem, int count,
                                                          double spacing_m,
                                                          const std::function<bool(const reposing::Push&)>& keep) {
  const Ranked r = rank(problem);
  std::vector<reposing::Push> out;
  for (std::size_t k = 0; k < r.order.size() && static_cast<int>(out.size()) < count; ++k) {
    const int i = r.order[k];
    const reposing::Push push = push_of(r.obs, i, r.scores.motion[static_cast<std::size_t>(i)], policy_settings_.scale);
    if (std::none_of(out.begin(), out.end(),
                     [&](const reposing::Push& p) { return (p.contact - push.contact).norm() < spacing_m; }) &&
        (!keep || keep(push)))
      out.push_back(push);
  }
  return out;
}

reposing::ReposeProposal LearnedReposer::propose(const reposing::ReposeProblem& problem) {
  const Ranked ranked = rank(problem);
  const Observation& obs = ranked.obs;
  const PointScores& scores = ranked.scores;
  const std::vector<int>& order = ranked.order;
  planners::PlannerOptions planner = reposer_mpc::ReachOptions{}.planner;
  planner.max_iterations = settings.plan_iterations;
  const reposer_mpc::PushChecks checks = reposer_mpc::push_checks(models_, problem, planner);

  reposing::ReposeProposal out;
  out.goal_flow_now = obs.goal_flow;  // a policy has no model to predict with: predicted_goal_flow stays NaN
  int checked = 0, blocked = 0;
  std::string last_why;
  for (const int i : order) {
    if (checked >= settings.max_checks) break;
    const auto push = push_of(obs, i, scores.motion[static_cast<std::size_t>(i)], policy_settings_.scale);
    if (!checks.clear(push)) {
      ++blocked;
      continue;
    }
    ++checked;
    last_why = checks.reachable(push);
    if (!last_why.empty()) continue;
    out.found = true;
    out.push = push;
    break;
  }
  if (!out.found)
    out.why_not = checked == 0 ? "every point's push would put the hand into the scene"
                               : "no reachable push among the " + std::to_string(checked) + " best points (last: " +
                                     last_why + ")";
  out.candidates = checked;
  out.summary = fmt::format("goal flow {:.3f} m, Q {:.3f} ({} checked, {} blocked)", obs.goal_flow,
                            scores.q.empty() ? 0.0 : scores.q[static_cast<std::size_t>(order.front())], checked, blocked);
  return out;
}

}  // namespace exg::reposer_learned
