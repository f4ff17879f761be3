// reposer_mpc::ReposerMpc — re-posing by planning through a physics model of its
// own (mpc_reposer.hpp), served as every reposer is (reposing::ReposerComponent):
// perception's object, the goal pose and the arm's joints in, the push to make out.
// It never reads the ground truth; mass and friction are nominal parameters.

#include "components/reposer_mpc/model_parameters.hpp"
#include "components/reposing/reposer_component.hpp"
#include "runtime/component/registry.hpp"

namespace exg::reposer_mpc {

class ReposerMpc : public reposing::ReposerComponent<MpcReposer> {
 public:
  explicit ReposerMpc(const component::ComponentOptions& o) : ReposerComponent(o, "mpc") {
    auto& p = params();
    declare_model_parameters(p);
    p.declare("rollouts", int64_t{96}, "model rollouts per decision (0: the time budget alone)", 0.0, 1e6);
    p.declare("time_budget_s", 0.0,
              "wall-clock limit per decision (0: none; a decision then repeats exactly, whatever the load)", 0.0, 60.0);
    p.declare("samples", int64_t{32}, "candidates per CEM iteration", 1.0, 10000.0);
    p.declare("elites", int64_t{6}, "best candidates that shape the next iteration", 1.0, 1000.0);
    p.declare("horizon", int64_t{1}, "pushes per candidate sequence (the first is executed)", 1.0, 5.0);
    p.declare("min_push_m", 0.03, "shortest push", 0.005, 0.5);
    p.declare("max_push_m", 0.25, "longest push", 0.01, 0.5);
    // Read for every decision: a new budget or sampler setting applies to the next one.
    for (const char* each_decision : live_model_parameters()) live(each_decision);
    for (const char* each_decision : {"rollouts", "time_budget_s", "samples", "elites", "horizon"}) live(each_decision);
    // A value that would cross the other is refused when set (and the old one kept).
    live("min_push_m", [this] { check_push_range(); });
    live("max_push_m", [this] { check_push_range(); });
  }

 protected:
  std::unique_ptr<MpcReposer> make_reposer() override {
    check_push_range();
    return make_mpc_reposer(params());
  }

  void apply_live_parameters(MpcReposer& r) override {
    apply_model_parameters(params(), r);
    MpcParams& p = r.params;
    p.max_rollouts = param<int>("rollouts");
    p.time_budget_s = param<double>("time_budget_s");
    p.samples = param<int>("samples");
    p.elites = param<int>("elites");
    p.horizon = param<int>("horizon");
    p.min_push_m = param<double>("min_push_m");
    p.max_push_m = param<double>("max_push_m");
  }

 private:
  void check_push_range() {
    if (param<double>("min_push_m") > param<double>("max_push_m"))
      throw std::invalid_argument("min_push_m must not exceed max_push_m");
  }
};

}  // namespace exg::reposer_mpc

EXG_REGISTER_COMPONENT(exg::reposer_mpc::ReposerMpc, "reposer_mpc::ReposerMpc")
