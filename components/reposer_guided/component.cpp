// reposer_guided::ReposerGuided — the learned critic picks the pushes, reposer_mpc's
// model checks them and searches on from the best (guided_reposer.hpp); served as every
// reposer is (reposing::ReposerComponent), so the lifecycle manager swaps it with
// reposer_mpc and reposer_learned at runtime.
#include "components/reposer_guided/guided_reposer.hpp"
#include "components/reposer_guided/model_defaults.hpp"
#include "components/reposer_learned/td3.hpp"
#include "components/reposing/reposer_component.hpp"
#include "runtime/component/registry.hpp"

namespace exg::reposer_guided {

class ReposerGuided : public reposing::ReposerComponent<GuidedReposer> {
 public:
  explicit ReposerGuided(const component::ComponentOptions& o) : ReposerComponent(o, "guided") {
    auto& p = params();
    reposer_mpc::declare_model_parameters(p, kModelDefaults);
    p.declare("checkpoint", std::string(EXG_SOURCE_DIR "/models/policies/learned.pt"),
              "the trained policy whose critic ranks the pushes (exg train's checkpoint.pt)");
    // 6 grasped as many boxes as 8 did (268 and 267 of seeds 0-199 and 1000-1099) in
    // 0.9 times the time (README, "reposer_guided").
    p.declare("candidates", int64_t{6},
              "the critic's best points, each pushed in the model as the actor says and tipped at tip_angles_deg",
              1.0, 1000.0);
    p.declare("spacing_m", 0.02, "least distance between the contacts of those pushes", 0.0, 0.5);
    p.declare("tip_angles_deg", std::vector<double>{30.0, 60.0},
              "besides the actor's push, tips into the face and up at these angles at each point (empty: none)");
    p.declare("tip_length_m", 0.3, "how long those tips are", 0.01, 0.5);
    p.declare("search_rollouts", int64_t{0},
              "rollouts in all of a search that goes on from those pushes (0: no search, the critic's pushes alone)",
              0.0, 10000.0);
    p.declare("fallback_rollouts", int64_t{kFallbackRollouts},
              "without the search: rollouts of reposer_mpc's search when none of the critic's pushes can be carried "
              "out (0: none, the decision finds nothing)",
              0.0, 10000.0);
    p.declare("torch_threads", int64_t{1}, "torch threads for the policy's forward pass", 1.0, 64.0);
    for (const char* each_decision : reposer_mpc::live_model_parameters()) live(each_decision);
    for (const char* each_decision : {"candidates", "spacing_m", "tip_angles_deg", "tip_length_m", "search_rollouts",
                                      "fallback_rollouts"})
      live(each_decision);
  }

 protected:
  std::unique_ptr<GuidedReposer> make_reposer() override {
    auto r = std::make_unique<GuidedReposer>(reposer_mpc::make_mpc_reposer(params()), param<std::string>("checkpoint"),
                                             param<std::string>("scene"),
                                             planners::load_gripper_facts(param<std::string>("gripper_file")));
    reposer_learned::Td3::set_threads(param<int>("torch_threads"));
    return r;
  }

  void apply_live_parameters(GuidedReposer& r) override {
    reposer_mpc::apply_model_parameters(params(), r.model());
    r.candidates = param<int>("candidates");
    r.spacing_m = param<double>("spacing_m");
    r.tip_angles_deg = param<std::vector<double>>("tip_angles_deg");
    r.tip_length_m = param<double>("tip_length_m");
    const int search = param<int>("search_rollouts");
    r.model().guide_starts_search = search > 0;
    if (search > 0) r.model().params.max_rollouts = search;
    r.model().fallback_rollouts = param<int>("fallback_rollouts");
  }
};

}  // namespace exg::reposer_guided

EXG_REGISTER_COMPONENT(exg::reposer_guided::ReposerGuided, "reposer_guided::ReposerGuided")
