// reposer_learned::ReposerLearned — re-posing by the trained HACMan policy. While
// active it serves exg/reposer/propose, the service every reposer serves, so the
// lifecycle manager can swap it with reposer_mpc: perception's object, the goal pose
// and the arm's joints in, the push to make out. The policy scores every object point
// (its first critic's Q of the actor's motion there); the best points in turn are
// checked (or, with point_temperature, points in the order of a draw from softmax(Q/T))
// as reposer_mpc checks its candidates — the hand clear of the scene, then the
// arm's very plan — and the first that passes is the action.
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "components/grasping/antipodal.hpp"
#include "components/reposer_learned/policy.hpp"
#include "components/reposer_learned/td3.hpp"
#include "components/reposer_mpc/reachability.hpp"
#include "components/reposing/seeds.hpp"
#include "exg/msg/eigen.hpp"
#include "exg/msg/validate.hpp"
#include "runtime/component/registry.hpp"

namespace exg::reposer_learned {

using namespace exg::msg;
using component::CallbackReturn;
using Clock = std::chrono::steady_clock;

class ReposerLearned : public component::Component {
 public:
  explicit ReposerLearned(const component::ComponentOptions& o) : Component(o) {
    auto& p = params();
    p.declare("checkpoint", std::string(EXG_SOURCE_DIR "/models/policies/learned.pt"),
              "the trained policy (exg train's checkpoint.pt)");
    p.declare("scene", std::string(EXG_SOURCE_DIR "/models/scene.xml"), "MJCF of the static scene");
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
  CallbackReturn on_configure() override {
    try {
      policy_ = Td3::load(param<std::string>("checkpoint"));
      settings_ = policy_settings(policy_->metadata());
    } catch (const std::exception& e) {
      return fail(std::string(e.what()) + " (train a policy with `exg train`; models/policies/README.md says how)");
    }
    Td3::set_threads(param<int>("threads"));
    scene_ = sample_scene_points(planners::load_scene_statics(param<std::string>("scene")));
    models_ = std::make_unique<grasping::GraspModels>();
    return CallbackReturn::SUCCESS;
  }
  // Only the active reposer answers: the service exists while active.
  CallbackReturn on_activate() override {
    service_ = make_service<ProposeRequest, ProposeReply>("exg/reposer/propose",
                                                          [this](const ProposeRequest& r) { return propose(r); });
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_deactivate() override {
    service_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_cleanup() override {
    service_.reset();
    models_.reset();
    policy_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_shutdown() override { return on_cleanup(); }

 private:
  ProposeReply propose(const ProposeRequest& r) {
    const auto t0 = Clock::now();
    msg::require_propose(r);
    const Eigen::Isometry3d pose = from_msg(r.object.box_pose), goal = from_msg(r.goal_pose);
    const Eigen::Vector3d size = from_msg(r.object.box_size);
    // The policy sees a normal at every point it may push on.
    if (r.object.completed_normals.size() != r.object.completed.size())
      throw std::invalid_argument("the object's completed surface needs a normal per point (" +
                                  std::to_string(r.object.completed.size() / 3) + " points, " +
                                  std::to_string(r.object.completed_normals.size() / 3) + " normals)");
    std::vector<Eigen::Vector3d> surface, normals;
    for (std::size_t i = 0; i + 2 < r.object.completed.size(); i += 3) {
      surface.emplace_back(r.object.completed[i], r.object.completed[i + 1], r.object.completed[i + 2]);
      normals.emplace_back(r.object.completed_normals[i], r.object.completed_normals[i + 1],
                           r.object.completed_normals[i + 2]);
    }
    std::mt19937_64 rng(reposing::mix_seed(static_cast<uint64_t>(param<int64_t>("seed")), r.rng_seed));
    const Observation obs = make_observation(surface, normals, pose, goal, scene_, settings_.observation, rng);
    const PointScores scores = policy_->evaluate(obs.features, obs.object_points);

    // The best points first; the first whose push the arm can carry out is the action.
    // With a temperature, Q/T plus Gumbel noise sorts them as a draw from softmax(Q/T)
    // without replacement would.
    std::vector<double> key(scores.q.begin(), scores.q.end());
    if (const double t = param<double>("point_temperature"); t > 0) {
      std::uniform_real_distribution<double> unit(1e-12, 1.0);
      for (double& k : key) k = k / t - std::log(-std::log(unit(rng)));
    }
    std::vector<int> order(scores.q.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return key[a] > key[b]; });
    models_->world.set_object({pose, size});
    planners::Joints start;
    std::copy(r.joints.begin(), r.joints.end(), start.begin());
    reposer_mpc::ReachOptions reach;
    reach.standoff_m = r.push_standoff;
    reach.speed_mps = r.push_speed;
    reach.planner.max_iterations = param<int>("plan_iterations");
    const auto clear = reposer_mpc::hand_clear_check(models_->hand, models_->world, reach.standoff_m);
    const auto reachable = reposer_mpc::push_plan_check(models_->robot, models_->world, start, reach);
    ProposeReply rep;
    rep.status.ok = true;
    rep.reposer = "learned";
    rep.component = full_name();
    rep.goal_flow_now = obs.goal_flow;
    rep.predicted_goal_flow = std::numeric_limits<double>::quiet_NaN();  // a policy has no model to predict with
    int checked = 0, blocked = 0;
    std::string last_why;
    for (const int i : order) {
      if (checked >= param<int>("max_checks")) break;
      const auto push = push_of(obs, i, scores.motion[static_cast<std::size_t>(i)], settings_.scale);
      if (!clear(push)) {
        ++blocked;
        continue;
      }
      ++checked;
      last_why = reachable(push);
      if (!last_why.empty()) continue;
      rep.found = true;
      rep.action = ReposeAction{to_msg(push.contact), to_msg(push.normal), to_msg(push.motion)};
      break;
    }
    if (!rep.found)
      rep.status.message = checked == 0 ? "every point's push would put the hand into the scene"
                                        : "no reachable push among the " + std::to_string(checked) +
                                              " best points (last: " + last_why + ")";
    rep.rollouts = static_cast<uint32_t>(checked);
    rep.decision_time = std::chrono::duration<double>(Clock::now() - t0).count();
    log().info("step {}: goal flow {:.3f} m, Q {:.3f} ({} checked, {} blocked, {:.2f} s){}", r.step, obs.goal_flow,
               scores.q[static_cast<std::size_t>(order.front())], checked, blocked, rep.decision_time,
               rep.found ? "" : ", none: " + rep.status.message);
    return rep;
  }

  std::unique_ptr<Td3> policy_;
  PolicySettings settings_;
  ScenePoints scene_;
  std::unique_ptr<grasping::GraspModels> models_;
  std::unique_ptr<dds::Service<ProposeRequest, ProposeReply>> service_;
};

}  // namespace exg::reposer_learned

EXG_REGISTER_COMPONENT(exg::reposer_learned::ReposerLearned, "reposer_learned::ReposerLearned")
