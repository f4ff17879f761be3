// The parameters of reposer_mpc's model and ensemble, shared by the components that
// plan through it (reposer_mpc, reposer_guided): declared once here, a reposer built
// from them, and the live ones handed over before each decision. Adapter code: the
// algorithms stay in mpc.hpp and mpc_reposer.hpp.
#pragma once
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "components/reposer_mpc/mpc_reposer.hpp"
#include "planners/scene_facts.hpp"
#include "runtime/component/parameters.hpp"

namespace exg::reposer_mpc {

// The names of those applied at every decision (for Component::live).
inline const std::vector<const char*>& live_model_parameters() {
  static const std::vector<const char*> names{"threads", "graspable_bonus_m", "seed", "timestep_s",
                                              "blocked_penalty_m", "max_push_force_N", "give_up_lag_m",
                                              "robust_candidates", "robust_quantile", "belief_sigma_m",
                                              "belief_share", "max_reach_checks", "skip_unmoved_repeat",
                                              "rollout_speedup", "two_push_rollouts", "model_wrist",
                                              "friction_cone"};
  return names;
}

// The defaults that differ between the components: reposer_mpc's here; reposer_guided
// sets its own where its measurements say so (README, "reposer_guided").
struct ModelDefaults {
  int64_t robust_candidates = 12;
  bool skip_unmoved_repeat = false;
  double rollout_speedup = 1;
  // Plans of two pushes once one at a time gets nowhere: reposer_mpc 184 of seeds 0-199
  // against 182, reposer_guided 192 against 181, 94 of 1000-1099 against 87 (README,
  // "reposer_mpc", "reposer_guided").
  int64_t two_push_rollouts = 48;
  // The arm's limits in the model's hand: measured with reposer_guided (README,
  // "Re-posing under physics it does not know"); reposer_mpc's figures are without them.
  double pusher_max_force_N = 0;
  bool model_wrist = false;
  // The sim's cone; reposer_mpc's figures are with it.
  const char* friction_cone = "elliptic";
};

inline void declare_model_parameters(component::Parameters& p, const ModelDefaults& defaults = {}) {
  p.declare("scene", std::string(planners::kSceneFile), "MJCF of the static scene");
  p.declare("gripper_file", std::string(planners::kGripperFile), "the gripper's facts");
  p.declare("threads", int64_t{0}, "rollout threads (0: one per core)", 0.0, 64.0);
  p.declare("density", 110.0, "nominal box density of the model (kg/m^3)", 1.0, 10000.0);
  p.declare("friction", 0.55, "nominal table and bin friction of the model", 0.0, 3.0);
  p.declare("timestep_s", 0.002, "physics step of the model", 0.0005, 0.01);
  p.declare({.name = "friction_cone",
             .default_value = std::string(defaults.friction_cone),
             .description = "the model's friction cone: the sim's elliptic, or pyramidal (a pushed box steps in "
                            "about 0.7 times the time, its friction softer)",
             .choices = {cone_name(mjCONE_ELLIPTIC), cone_name(mjCONE_PYRAMIDAL)}});
  p.declare("pusher_max_force_N", defaults.pusher_max_force_N,
            "most force the model's hand pushes with sideways, as the arm's wrist torque allows (0: no limit)", 0.0,
            1000.0);
  p.declare("rollout_speedup", defaults.rollout_speedup,
            "the model's hand pushes this many times faster than the executive will (1: as executed)", 1.0, 8.0);
  p.declare("graspable_bonus_m", 0.25,
            "goal flow a push earns by leaving the box where a grasp fits (0: goal flow alone)", 0.0, 10.0);
  p.declare("blocked_penalty_m", 0.05,
            "goal flow added to a push the model's hand gives up on (where the arm would report it blocked)", 0.0, 10.0);
  // Off by default: avoiding what the model's hand gave up on cost more boxes than it
  // saved (README, "Re-posing under physics it does not know"); the arm's are 40 N, 4 cm.
  p.declare("max_push_force_N", 0.0,
            "contact force at which the model's hand gives up, as the arm does at the sim's limit (0: never)", 0.0, 500.0);
  p.declare("give_up_lag_m", 0.0,
            "how far the model's hand may fall behind a push before it gives up, as the arm does (0: never)", 0.0, 1.0);
  // The sim's friction range is 0.3-0.8 and its density 50-170 kg/m^3 (components/sim/episode.hpp).
  p.declare("ensemble_frictions", std::vector<double>{0.35, 0.75},
            "table and bin frictions of the ensemble's other models (empty: the nominal model alone)");
  p.declare("ensemble_densities", std::vector<double>{80.0, 140.0},
            "box densities of those models (kg/m^3), one per friction");
  p.declare("robust_candidates", defaults.robust_candidates, "best candidates re-scored in every model of the ensemble",
            0.0, 1000.0);
  p.declare("robust_quantile", 1.0, "quantile of a candidate's costs over the ensemble it is ranked by (1: worst)",
            0.0, 1.0);
  p.declare("belief_sigma_m", 0.0,
            "goal flow between a model's replay of the last push and what perception saw that makes the model "
            "e^-1/2 times less likely (0: no belief, every model of the ensemble always in play)", 0.0, 1.0);
  p.declare("belief_share", 0.1, "models less likely than this share of the likeliest sit a decision out", 0.0, 1.0);
  p.declare("max_reach_checks", int64_t{12}, "best candidates whose push is checked for the arm's reach", 1.0, 1000.0);
  // Off for reposer_mpc, which was not measured with it (its search draws anew at every
  // step); reposer_guided's critic sees the same box and ranks the same push again.
  p.declare("skip_unmoved_repeat", defaults.skip_unmoved_repeat,
            "do not propose again a push that left the box where it was (under 5 mm of goal flow) until the box moves");
  p.declare("model_wrist", defaults.model_wrist,
            "the model's hand carries the arm's last link (link7) above it, which a box tipped up tall meets");
  p.declare("two_push_rollouts", defaults.two_push_rollouts,
            "two-push sequences searched once a step got the box no nearer the goal, where the decided push would "
            "not either and leaves it ungraspable (0: none)",
            0.0, 10000.0);
  p.declare("seed", int64_t{1}, "random seed of the sampler (mixed with each request's rng_seed)", 0.0, 1e15);
}

// @throws std::invalid_argument for an ensemble whose lists differ in length or hold a
// value out of range; std::runtime_error when the scene cannot be loaded.
inline std::unique_ptr<MpcReposer> make_mpc_reposer(const component::Parameters& p) {
  NominalPhysics physics;
  const planners::GripperFacts gripper = planners::load_gripper_facts(p.get<std::string>("gripper_file"));
  physics.pad_friction = gripper.pad_friction;
  physics.density = p.get<double>("density");
  physics.friction = p.get<double>("friction");
  physics.pusher_max_force_N = p.get<double>("pusher_max_force_N");
  auto r = std::make_unique<MpcReposer>(p.get<std::string>("scene"), physics, gripper);
  const auto frictions = p.get<std::vector<double>>("ensemble_frictions");
  const auto densities = p.get<std::vector<double>>("ensemble_densities");
  if (frictions.size() != densities.size())
    throw std::invalid_argument("ensemble_frictions and ensemble_densities must have one entry each per model (" +
                                std::to_string(frictions.size()) + " and " + std::to_string(densities.size()) + ")");
  for (std::size_t i = 0; i < frictions.size(); ++i) {
    if (!(frictions[i] >= 0 && frictions[i] <= 3) || !(densities[i] >= 1 && densities[i] <= 10000))
      throw std::invalid_argument("ensemble model " + std::to_string(i) +
                                  ": friction must be in [0, 3] and density in [1, 10000] kg/m^3");
    NominalPhysics v = physics;
    v.friction = frictions[i];
    v.density = densities[i];
    r->variants.push_back(v);
  }
  return r;
}

inline void apply_model_parameters(const component::Parameters& p, MpcReposer& r) {
  MpcParams& m = r.params;
  m.threads = p.get<int>("threads");
  m.graspable_bonus_m = p.get<double>("graspable_bonus_m");
  m.seed = static_cast<uint64_t>(p.get<int64_t>("seed"));
  r.timestep_s = p.get<double>("timestep_s");
  r.friction_cone = cone_named(p.get<std::string>("friction_cone"));
  r.rollout_speedup = p.get<double>("rollout_speedup");
  m.blocked_penalty_m = p.get<double>("blocked_penalty_m");
  m.rollout.give_up_force_N = p.get<double>("max_push_force_N");
  m.rollout.give_up_lag_m = p.get<double>("give_up_lag_m");
  m.robust_candidates = p.get<int>("robust_candidates");
  m.robust_quantile = p.get<double>("robust_quantile");
  m.max_reach_checks = p.get<int>("max_reach_checks");
  r.belief_sigma_m = p.get<double>("belief_sigma_m");
  r.belief_share = p.get<double>("belief_share");
  r.skip_unmoved_repeat = p.get<bool>("skip_unmoved_repeat");
  r.two_push_rollouts = p.get<int>("two_push_rollouts");
  r.model_wrist = p.get<bool>("model_wrist");
}

}  // namespace exg::reposer_mpc
