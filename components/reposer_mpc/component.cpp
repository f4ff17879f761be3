// reposer_mpc::ReposerMpc — re-posing by planning through a physics model of its
// own. While active it serves exg/reposer/propose (the service every reposer
// serves, so the lifecycle manager can swap them): perception's object, the goal
// pose and the arm's joints in, the push to make out. It never reads the ground
// truth; mass and friction are nominal parameters.
#include <yaml-cpp/yaml.h>

#include "components/reposer_mpc/reachability.hpp"
#include "exg/msg/eigen.hpp"
#include "runtime/component/registry.hpp"
#include "components/reposing/seeds.hpp"
#include "exg/msg/validate.hpp"

namespace exg::reposer_mpc {

using namespace exg::msg;
using component::CallbackReturn;

class ReposerMpc : public component::Component {
 public:
  explicit ReposerMpc(const component::ComponentOptions& o) : Component(o) {
    auto& p = params();
    p.declare("scene", std::string(EXG_SOURCE_DIR "/models/scene.xml"), "MJCF of the static scene");
    p.declare("gripper_file", std::string(EXG_SOURCE_DIR "/bringup/params/gripper.yaml"), "the gripper's facts");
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
    p.declare("seed", int64_t{1}, "random seed of the sampler (mixed with each request's rng_seed)", 0.0, 1e15);
    // Read for every decision: a new budget or sampler setting applies to the next one.
    for (const char* each_decision : {"rollouts", "time_budget_s", "threads", "samples", "elites", "horizon", "min_push_m",
                                      "max_push_m", "graspable_bonus_m", "seed", "timestep_s"})
      live(each_decision);
  }

 protected:
  CallbackReturn on_configure() override {
    try {
      const YAML::Node g = YAML::LoadFile(param<std::string>("gripper_file"));
      physics_.pad_friction = g["pad_friction"].as<double>(physics_.pad_friction);
    } catch (const YAML::Exception& e) {
      return fail("gripper_file: " + std::string(e.what()));
    }
    if (param<double>("min_push_m") > param<double>("max_push_m")) return fail("min_push_m must not exceed max_push_m");
    statics_ = planners::load_scene_statics(param<std::string>("scene"));
    models_ = std::make_unique<grasping::GraspModels>();
    grasp_world_ = std::make_unique<planners::CollisionWorld>(param<std::string>("scene"));
    hand_ = models_->hand.at(Eigen::Isometry3d::Identity(), 0.0);
    physics_.density = param<double>("density");
    physics_.friction = param<double>("friction");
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
    grasp_world_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_shutdown() override { return on_cleanup(); }

 private:
  ProposeReply propose(const ProposeRequest& r) {
    msg::require_propose(r);
    ObjectView view;
    view.pose = from_msg(r.object.box_pose);
    view.size = from_msg(r.object.box_size);
    if (!view.pose.matrix().allFinite() || !view.size.allFinite() || view.size.minCoeff() <= 0)
      throw std::invalid_argument("the object's box must have a finite pose and a positive size");
    view.surface = r.object.completed;
    view.surface_normals = r.object.completed_normals;
    view.floor_z = r.object.floor_z;
    const Eigen::Isometry3d goal = from_msg(r.goal_pose);
    if (!goal.matrix().allFinite()) throw std::invalid_argument("the goal pose is not finite");

    MpcParams p;
    p.max_rollouts = param<int>("rollouts");
    p.time_budget_s = param<double>("time_budget_s");
    if (p.max_rollouts <= 0 && p.time_budget_s <= 0)
      throw std::invalid_argument("rollouts and time_budget_s are both 0: a decision needs one of them");
    p.threads = param<int>("threads");
    p.samples = param<int>("samples");
    p.elites = param<int>("elites");
    p.horizon = param<int>("horizon");
    p.min_push_m = param<double>("min_push_m");
    p.max_push_m = param<double>("max_push_m");
    p.graspable_bonus_m = param<double>("graspable_bonus_m");
    p.seed = reposing::mix_seed(static_cast<uint64_t>(param<int64_t>("seed")), r.rng_seed);
    p.rollout.speed_mps = r.push_speed;  // the push as the executive will carry it out
    const InternalModel model(statics_, hand_, view.size, physics_, param<double>("timestep_s"));

    models_->world.set_object({view.pose, view.size});
    planners::Joints start;
    std::copy(r.joints.begin(), r.joints.end(), start.begin());
    ReachOptions reach;
    reach.standoff_m = r.push_standoff;
    reach.speed_mps = p.rollout.speed_mps;
    const Decision d = decide(model, view, goal, push_plan_check(models_->robot, models_->world, start, reach), p,
                              hand_clear_check(models_->hand, models_->world, reach.standoff_m),
                              p.graspable_bonus_m > 0 ? grasp_check(models_->hand, *grasp_world_, view.size) : nullptr);

    ProposeReply rep;
    rep.status.ok = true;
    rep.found = d.found;
    rep.status.message = d.why_not;
    rep.reposer = "mpc";
    rep.component = full_name();
    rep.action = ReposeAction{to_msg(d.action.contact), to_msg(d.action.normal), to_msg(d.action.motion)};
    rep.goal_flow_now = d.goal_flow_now;
    rep.predicted_goal_flow = d.predicted_goal_flow;
    rep.rollouts = static_cast<uint32_t>(d.rollouts);
    rep.decision_time = d.seconds;
    log().info("step {}: goal flow {:.3f} m -> {:.3f} m predicted{} ({} rollouts, {} graspable, {} iterations, {:.2f} s){}",
               r.step, d.goal_flow_now, d.predicted_goal_flow, d.predicted_graspable ? ", graspable" : "", d.rollouts,
               d.graspable_ends, d.iterations, d.seconds,
               d.found ? "" : ", none: " + d.why_not);
    return rep;
  }

  NominalPhysics physics_;
  std::vector<StaticGeom> statics_;
  std::unique_ptr<grasping::GraspModels> models_;
  std::unique_ptr<planners::CollisionWorld> grasp_world_;  // the grasp check moves its object
  std::vector<planners::PlacedShape> hand_;
  std::unique_ptr<dds::Service<ProposeRequest, ProposeReply>> service_;
};

}  // namespace exg::reposer_mpc

EXG_REGISTER_COMPONENT(exg::reposer_mpc::ReposerMpc, "reposer_mpc::ReposerMpc")
