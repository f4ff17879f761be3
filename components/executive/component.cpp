// executive::Executive — runs episodes over the system's services. Serves
// exg/executive/run_episode (seed, reposer) → EpisodeResult. It never reads the
// ground truth and judges its grasp by the finger width alone; the evaluator judges
// success from the ground truth.
#include "components/executive/episode.hpp"
#include "runtime/component/registry.hpp"

namespace exg::executive {

using namespace exg::msg;
using component::CallbackReturn;

class Executive : public component::Component {
 public:
  explicit Executive(const component::ComponentOptions& o) : Component(o) {
    serves("run_episode");
    subscribes("exg/*/events");  // the lifecycle manager's (its name is a parameter): a loss cuts an episode short
    // An episode's calls (episode.cpp); never the sim's ground truth.
    for (const char* s : {"exg/sim/reset", "exg/sim/capture", "exg/perception/perceive", "exg/grasping/detect_planar",
                          "exg/grasping/detect_6dof", "exg/pose_reasoner/reason", "exg/motion/plan", "exg/sim/execute",
                          "exg/reposer/propose"})
      calls(s);
    params().declare("service_timeout_s", 30.0, "timeout of each call to another component", 0.1, 600.0);
    params().declare("plan_timeout_s", 120.0, "timeout of a motion plan (motion's own safety net is 60 s)", 0.1, 600.0);
    params().declare("max_grasp_attempts", int64_t{10}, "best grasps tried in turn when planning fails", 1.0, 100.0);
    params().declare("hold_s", 1.0, "the arm holds the lifted object still this long before judging the grasp", 0.0, 30.0);
    params().declare("gripper_file", std::string(planners::kGripperFile), "the gripper's facts");
    params().declare("min_grasp_width_m", 0.01, "fingers closer than this after closing hold nothing (below the stroke)",
                     0.0, 1.0);
    params().declare("max_width_drift_m", 0.005, "the finger width may change this much through lift and hold", 0.0,
                     1.0);
    params().declare("max_steps", int64_t{10}, "re-posing steps when the request does not say", 0.0, 100.0);
    params().declare("propose_timeout_s", 60.0, "timeout of a reposer's decision", 0.1, 600.0);
    params().declare("push_speed_mps", 0.08, "hand speed along a push", 0.005, 0.5);
    params().declare("push_standoff_m", 0.05, "pre-contact distance of a push's approach", 0.0, 0.3);
    params().declare("manager", std::string("lifecycle_manager"),
                     "lifecycle manager whose events say a component is lost (empty: none)");
    params().declare("restore_timeout_s", 60.0, "how long an episode waits for a lost component to be restored", 0.0,
                     3600.0);
  }

 protected:
  CallbackReturn on_configure() override {
    gripper_ = planners::load_gripper_facts(param<std::string>("gripper_file"));
    runner_ = std::make_unique<EpisodeRunner>(participant(), param<std::string>("manager"), full_name());
    service_ = make_service<RunEpisodeRequest, RunEpisodeReply>("run_episode", [this](const RunEpisodeRequest& r) {
      if (state() != component::State::ACTIVE) throw std::runtime_error("executive is not active");
      if (r.reposer.size() > 64 || r.reposer.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
        throw std::invalid_argument("reposer must be a kind name such as mpc, learned, guided or none (got '" + r.reposer + "')");
      if (r.max_steps < 0 || r.max_steps > 100) throw std::invalid_argument("max_steps must be in [0, 100]");
      EpisodeOptions o;
      o.gripper = gripper_;
      if (param<double>("min_grasp_width_m") >= gripper_.stroke_m)
        throw std::invalid_argument("min_grasp_width_m must be below the gripper's stroke (" +
                                    std::to_string(gripper_.stroke_m) + " m)");
      o.service_timeout = std::chrono::milliseconds(static_cast<int64_t>(1000 * param<double>("service_timeout_s")));
      o.plan_timeout = std::chrono::milliseconds(static_cast<int64_t>(1000 * param<double>("plan_timeout_s")));
      o.max_grasp_attempts = param<int>("max_grasp_attempts");
      o.hold_s = param<double>("hold_s");
      o.grasp_judgement.min_width_m = param<double>("min_grasp_width_m");
      o.grasp_judgement.max_drift_m = param<double>("max_width_drift_m");
      o.max_steps = r.max_steps > 0 ? r.max_steps : param<int>("max_steps");
      o.propose_timeout = std::chrono::milliseconds(static_cast<int64_t>(1000 * param<double>("propose_timeout_s")));
      o.push_speed_mps = param<double>("push_speed_mps");
      o.push_standoff_m = param<double>("push_standoff_m");
      o.restore_timeout = std::chrono::milliseconds(static_cast<int64_t>(1000 * param<double>("restore_timeout_s")));
      RunEpisodeReply rep;
      rep.result = runner_->run(r.seed, r.reposer.empty() ? "none" : r.reposer, o);
      // Asked for a reposer that is not the active one: every episode would say the
      // same, so the reply is an error (the result says which one is active).
      rep.status.ok = rep.result.failure_reason != "wrong_reposer";
      rep.status.message = rep.status.ok ? "" : rep.result.failure_detail;
      log().info("episode {}: {}", r.seed, rep.result.failure_reason.empty() ? "grasped" : rep.result.failure_reason);
      return rep;
    });
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_cleanup() override {
    service_.reset();
    runner_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_shutdown() override { return on_cleanup(); }

 private:
  planners::GripperFacts gripper_{};
  std::unique_ptr<EpisodeRunner> runner_;
  std::unique_ptr<dds::Service<RunEpisodeRequest, RunEpisodeReply>> service_;
};

}  // namespace exg::executive

EXG_REGISTER_COMPONENT(exg::executive::Executive, "executive::Executive")
