// motion::Motion — planners/ over DDS. Serves exg/motion/plan: a start state, a
// primitive (joint goal, push or grasp) and the object to avoid, answered with
// timed joint trajectories and gripper moves, or the typed failure and its reason.
#include "exg/msg/eigen.hpp"
#include "planners/primitives.hpp"
#include "planners/scene_facts.hpp"
#include "runtime/component/registry.hpp"
#include "exg/msg/validate.hpp"

namespace exg::motion {

using namespace exg::msg;
using component::CallbackReturn;
using planners::Joints;

namespace {

JointTrajectory to_msg(const std::vector<planners::TimedPoint>& pts, double goal_tolerance) {
  JointTrajectory t;
  t.has_velocities = true;
  t.goal_tolerance = goal_tolerance;
  for (const auto& p : pts) {
    TrajectoryPoint m{};
    m.time_from_start = p.time_from_start;
    std::copy(p.positions.begin(), p.positions.end(), m.positions.begin());
    std::copy(p.velocities.begin(), p.velocities.end(), m.velocities.begin());
    t.points.push_back(m);
  }
  return t;
}

}  // namespace

class Motion : public component::Component {
 public:
  explicit Motion(const component::ComponentOptions& o) : Component(o) {
    serves("plan");
    params().declare("robot", std::string(planners::kRobotFile), "MJCF of the arm and hand");
    params().declare("scene", std::string(planners::kSceneFile), "MJCF of the static scene");
    params().declare("gripper_file", std::string(planners::kGripperFile), "the gripper's facts (how wide it opens)");
    component::ParamDecl planner{"planner", std::string("RRTConnect"), "OMPL geometric planner (the KPIECE family and SBL do not repeat a plan exactly)", {}, {}, planners::planner_names()};
    params().declare(planner);
    params().declare("max_iterations", int64_t{4000}, "planner iterations per free-space motion (repeat on any load)",
                     1.0, 1e7);
    params().declare("timeout_s", 60.0, "safety net: wall-clock limit per free-space motion (a plan it stops depends on the load)", 0.01, 600.0);
    params().declare("padding_m", 0.005, "safety margin around the robot's collision shapes", 0.0, 0.05);
    for (const char* each_request : {"planner", "max_iterations", "timeout_s"}) live(each_request);
  }

 protected:
  CallbackReturn on_configure() override {
    robot_ = std::make_unique<planners::RobotModel>(param<std::string>("robot"),
                                                    planners::load_gripper_facts(param<std::string>("gripper_file"),
                                                                                  param<std::string>("robot")));
    world_ = std::make_unique<planners::CollisionWorld>(param<std::string>("scene"), param<double>("padding_m"));
    service_ = make_service<PlanRequest, PlanReply>("plan", [this](const PlanRequest& r) { return plan(r); });
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_cleanup() override {
    service_.reset();
    world_.reset();
    robot_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_shutdown() override { return on_cleanup(); }

 private:
  PlanReply plan(const PlanRequest& r) {
    if (state() != component::State::ACTIVE)
      throw std::runtime_error("motion is not active (it is " + std::string(component::to_string(state())) + ")");
    check_request(r);
    Joints start;
    std::copy(r.start.begin(), r.start.end(), start.begin());
    planners::PlannerOptions o;
    o.planner = r.planner.empty() ? param<std::string>("planner") : r.planner;
    o.max_iterations = param<int>("max_iterations");
    o.timeout_s = r.timeout > 0 ? r.timeout : param<double>("timeout_s");
    world_->clear_object();
    if (r.world.has_box) world_->set_object({from_msg(r.world.box_pose), from_msg(r.world.box_size)});
    else if (!r.world.cloud.empty())
      world_->set_object_cloud(r.world.cloud, r.world.cloud_resolution > 0 ? r.world.cloud_resolution : 0.01);

    planners::Plan result;
    switch (r.kind) {
      case PrimitiveKind::PRIMITIVE_JOINT_GOAL: {
        Joints goal;
        std::copy(r.joint_goal.begin(), r.joint_goal.end(), goal.begin());
        const auto path = planners::plan_joint_path(*robot_, *world_, start, goal, o);
        result.status = path.status;
        result.message = path.message;
        result.planning_time_s = path.planning_time_s;
        if (path.status == planners::PlanStatus::SUCCESS)
          result.segments.push_back(
              {planners::Segment::Kind::trajectory, "move", planners::time_parameterize(path.waypoints), 0, 0});
        break;
      }
      case PrimitiveKind::PRIMITIVE_PUSH: {
        planners::PushRequest p;
        p.contact = from_msg(r.push.contact);
        p.normal = from_msg(r.push.normal);
        p.motion = from_msg(r.push.motion);
        if (r.push.standoff > 0) p.standoff_m = r.push.standoff;
        if (r.push.speed > 0) p.speed_mps = r.push.speed;
        result = planners::plan_push(*robot_, *world_, start, p, o);
        break;
      }
      case PrimitiveKind::PRIMITIVE_GRASP: {
        planners::GraspRequest g;
        g.tcp = from_msg(r.grasp.tcp);
        g.opening_m = r.grasp.opening;
        if (r.grasp.approach > 0) g.approach_m = r.grasp.approach;
        if (r.grasp.lift > 0) g.lift_m = r.grasp.lift;
        if (r.grasp.speed > 0) g.speed_mps = r.grasp.speed;
        result = planners::plan_grasp(*robot_, *world_, start, g, o);
        break;
      }
      default:
        throw std::invalid_argument("unknown primitive kind " + std::to_string(static_cast<int>(r.kind)));
    }
    PlanReply rep;
    rep.result = static_cast<PlanStatusId>(static_cast<int>(result.status));
    rep.status.ok = result.ok();
    rep.status.message = result.ok() ? "" : planners::to_string(result.status) + ": " + result.message;
    rep.planning_time = result.planning_time_s;
    for (const auto& s : result.segments)
      rep.segments.push_back(PlanSegment{s.label, s.kind == planners::Segment::Kind::gripper, s.gripper_width_m,
                                         to_msg(s.points, s.goal_tolerance_rad)});
    if (!result.ok()) log().warn("{}", rep.status.message);
    return rep;
  }

  // What each primitive needs to be finite; the planners judge reachability and limits.
  static void check_request(const PlanRequest& r) {
    msg::require_joints(r.start, "start");
    if (!(r.timeout >= 0 && r.timeout <= 600)) throw std::invalid_argument("timeout must be in [0, 600] s");
    if (r.world.has_box) {
      msg::require_pose(r.world.box_pose, "world.box_pose");
      msg::require_size(r.world.box_size, "world.box_size");
    } else {
      msg::require_points(r.world.cloud, "world.cloud");
    }
    switch (r.kind) {
      case PrimitiveKind::PRIMITIVE_JOINT_GOAL: msg::require_joints(r.joint_goal, "joint_goal"); break;
      case PrimitiveKind::PRIMITIVE_PUSH:
        msg::require_vector(r.push.contact, "push.contact");
        msg::require_vector(r.push.normal, "push.normal");
        msg::require_vector(r.push.motion, "push.motion");
        msg::require_finite(r.push.standoff, "push.standoff");
        msg::require_finite(r.push.speed, "push.speed");
        break;
      case PrimitiveKind::PRIMITIVE_GRASP:
        msg::require_pose(r.grasp.tcp, "grasp.tcp");
        for (double v : {r.grasp.opening, r.grasp.approach, r.grasp.lift, r.grasp.speed}) msg::require_finite(v, "grasp");
        break;
      default: break;
    }
  }

  std::unique_ptr<planners::RobotModel> robot_;
  std::unique_ptr<planners::CollisionWorld> world_;
  std::unique_ptr<dds::Service<PlanRequest, PlanReply>> service_;
};

}  // namespace exg::motion

EXG_REGISTER_COMPONENT(exg::motion::Motion, "motion::Motion")
