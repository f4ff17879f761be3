// reposer_mpc::ReposerMpc — re-posing by planning through a physics model of its
// own (mpc_reposer.hpp), served as every reposer is (reposing::ReposerComponent):
// perception's object, the goal pose and the arm's joints in, the push to make out.
// It never reads the ground truth; mass and friction are nominal parameters.

#include "components/reposer_mpc/mpc_reposer.hpp"
#include "components/reposing/reposer_component.hpp"
#include "planners/scene_facts.hpp"
#include "runtime/component/registry.hpp"

namespace exg::reposer_mpc {

class ReposerMpc : public reposing::ReposerComponent<MpcReposer> {
 public:
  explicit ReposerMpc(const component::ComponentOptions& o) : ReposerComponent(o, "mpc") {
    auto& p = params();
    p.declare("scene", std::string(planners::kSceneFile), "MJCF of the static scene");
    p.declare("gripper_file", std::string(planners::kGripperFile), "the gripper's facts");
    p.declare("rollouts", int64_t{96}, "model rollouts per decision (0: the time budget alone)", 0.0, 1e6);
    p.declare("time_budget_s", 0.0,
              "wall-clock limit per decision (0: none; a decision then repeats exactly, whatever the load)", 0.0, 60.0);
    p.declare("threads", int64_t{0}, "rollout threads (0: one per core)", 0.0, 64.0);
    p.declare("samples", int64_t{32}, "candidates per CEM iteration", 1.0, 10000.0);
    p.declare("elites", int64_t{6}, "best candidates that shape the next iteration", 1.0, 1000.0);
    p.declare("horizon", int64_t{1}, "pushes per candidate sequence (the first is executed)", 1.0, 5.0);
    p.declare("min_push_m", 0.03, "shortest push", 0.005, 0.5);
    p.declare("max_push_m", 0.25, "longest push", 0.01, 0.5);
    p.declare("density", 110.0, "nominal box density of the model (kg/m^3)", 1.0, 10000.0);
    p.declare("friction", 0.55, "nominal table and bin friction of the model", 0.0, 3.0);
    p.declare("timestep_s", 0.002, "physics step of the model", 0.0005, 0.01);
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
    p.declare("robust_candidates", int64_t{12}, "best candidates re-scored in every model of the ensemble", 0.0, 1000.0);
    p.declare("robust_quantile", 1.0, "quantile of a candidate's costs over the ensemble it is ranked by (1: worst)",
              0.0, 1.0);
    p.declare("belief_sigma_m", 0.0,
              "goal flow between a model's replay of the last push and what perception saw that makes the model "
              "e^-1/2 times less likely (0: no belief, every model of the ensemble always in play)", 0.0, 1.0);
    p.declare("belief_share", 0.1, "models less likely than this share of the likeliest sit a decision out", 0.0, 1.0);
    p.declare("seed", int64_t{1}, "random seed of the sampler (mixed with each request's rng_seed)", 0.0, 1e15);
    // Read for every decision: a new budget or sampler setting applies to the next one.
    for (const char* each_decision : {"rollouts", "time_budget_s", "threads", "samples", "elites", "horizon",
                                      "graspable_bonus_m", "seed", "timestep_s", "blocked_penalty_m",
                                      "max_push_force_N", "give_up_lag_m", "robust_candidates", "robust_quantile",
                                      "belief_sigma_m", "belief_share"})
      live(each_decision);
    // A value that would cross the other is refused when set (and the old one kept).
    live("min_push_m", [this] { check_push_range(); });
    live("max_push_m", [this] { check_push_range(); });
  }

 protected:
  std::unique_ptr<MpcReposer> make_reposer() override {
    NominalPhysics physics;
    const planners::GripperFacts gripper = planners::load_gripper_facts(param<std::string>("gripper_file"));
    physics.pad_friction = gripper.pad_friction;
    physics.density = param<double>("density");
    physics.friction = param<double>("friction");
    check_push_range();
    auto r = std::make_unique<MpcReposer>(param<std::string>("scene"), physics, gripper);
    const auto frictions = param<std::vector<double>>("ensemble_frictions");
    const auto densities = param<std::vector<double>>("ensemble_densities");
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

  void apply_live_parameters(MpcReposer& r) override {
    MpcParams& p = r.params;
    p.max_rollouts = param<int>("rollouts");
    p.time_budget_s = param<double>("time_budget_s");
    p.threads = param<int>("threads");
    p.samples = param<int>("samples");
    p.elites = param<int>("elites");
    p.horizon = param<int>("horizon");
    p.min_push_m = param<double>("min_push_m");
    p.max_push_m = param<double>("max_push_m");
    p.graspable_bonus_m = param<double>("graspable_bonus_m");
    p.seed = static_cast<uint64_t>(param<int64_t>("seed"));
    r.timestep_s = param<double>("timestep_s");
    p.blocked_penalty_m = param<double>("blocked_penalty_m");
    p.rollout.give_up_force_N = param<double>("max_push_force_N");
    p.rollout.give_up_lag_m = param<double>("give_up_lag_m");
    p.robust_candidates = param<int>("robust_candidates");
    p.robust_quantile = param<double>("robust_quantile");
    r.belief_sigma_m = param<double>("belief_sigma_m");
    r.belief_share = param<double>("belief_share");
  }

 private:
  void check_push_range() {
    if (param<double>("min_push_m") > param<double>("max_push_m"))
      throw std::invalid_argument("min_push_m must not exceed max_push_m");
  }
};

}  // namespace exg::reposer_mpc

EXG_REGISTER_COMPONENT(exg::reposer_mpc::ReposerMpc, "reposer_mpc::ReposerMpc")
