// reposer_learned::ReposerLearned — re-posing by the trained HACMan policy
// (learned_reposer.hpp), served as every reposer is (reposing::ReposerComponent), so
// the lifecycle manager can swap it with reposer_mpc: perception's object, the goal
// pose and the arm's joints in, the push to make out.
#include "components/reposer_learned/learned_reposer.hpp"
#include "components/reposer_learned/td3.hpp"
#include "planners/scene_facts.hpp"
#include "components/reposing/reposer_component.hpp"
#include "runtime/component/registry.hpp"

namespace exg::reposer_learned {

class ReposerLearned : public reposing::ReposerComponent<LearnedReposer> {
 public:
  explicit ReposerLearned(const component::ComponentOptions& o) : ReposerComponent(o, "learned") {
    auto& p = params();
    p.declare("checkpoint", std::string(EXG_SOURCE_DIR "/models/policies/learned.pt"),
              "the trained policy (exg train's checkpoint.pt)");
    p.declare("scene", std::string(planners::kSceneFile), "MJCF of the static scene");
    p.declare("gripper_file", std::string(planners::kGripperFile), "the gripper's facts");
    p.declare("threads", int64_t{1}, "torch threads for the policy's forward pass", 1.0, 64.0);
    p.declare("max_checks", int64_t{12}, "best-scored points whose push is checked for reachability", 1.0, 1000.0);
    p.declare("plan_iterations", int64_t{400}, "planner iterations of each reachability check", 1.0, 1e6);
    p.declare("seed", int64_t{1}, "seed of the observation's point draw (mixed with each request's rng_seed)", 0.0,
              1e15);
    p.declare("point_temperature", 0.0,
              "0: points in order of Q (argmax first, HACMan's rule at evaluation); T > 0: in the order of a draw "
              "without replacement from softmax(Q / T), as the policy explored in training", 0.0, 10.0);
    // Read for every decision: a new budget applies to the next one.
    for (const char* each_decision : {"max_checks", "plan_iterations", "seed", "point_temperature"}) live(each_decision);
  }

 protected:
  std::unique_ptr<LearnedReposer> make_reposer() override {
    auto r = std::make_unique<LearnedReposer>(param<std::string>("checkpoint"), param<std::string>("scene"),
                                              planners::load_gripper_facts(param<std::string>("gripper_file")));
    Td3::set_threads(param<int>("threads"));
    return r;
  }

  void apply_live_parameters(LearnedReposer& r) override {
    r.settings.max_checks = param<int>("max_checks");
    r.settings.plan_iterations = param<int>("plan_iterations");
    r.settings.seed = static_cast<uint64_t>(param<int64_t>("seed"));
    r.settings.point_temperature = param<double>("point_temperature");
  }
};

}  // namespace exg::reposer_learned

EXG_REGISTER_COMPONENT(exg::reposer_learned::ReposerLearned, "reposer_learned::ReposerLearned")
