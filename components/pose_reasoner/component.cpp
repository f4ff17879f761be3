// pose_reasoner::PoseReasoner — which resting pose would be graspable. Serves
// exg/pose_reasoner/reason on perception's object estimate and publishes the
// answer on exg/pose_reasoner/goal.
#include "exg/msg/eigen.hpp"
#include "components/pose_reasoner/pose_reasoner.hpp"
#include "runtime/component/registry.hpp"
#include "exg/msg/validate.hpp"

namespace exg::pose_reasoner {

using namespace exg::msg;
using component::CallbackReturn;

class PoseReasoner : public component::Component {
 public:
  explicit PoseReasoner(const component::ComponentOptions& o) : Component(o) {
    publishes("goal");
    serves("reason");
    params().declare("yaw_samples", int64_t{4}, "yaws tried per resting face, over a half turn", 1.0, 90.0);
    params().declare("grasps_checked", int64_t{12}, "best grasps tried for reachability per pose", 1.0, 1000.0);
    params().declare("friction", 0.5, "friction coefficient of the antipodal test", 0.0, 5.0);
    params().declare("gripper_file", std::string(planners::kGripperFile), "the gripper's facts");
    params().declare("scene", std::string(planners::kSceneFile), "MJCF of the scene, whose bin the goal stays in");
  }

 protected:
  CallbackReturn on_configure() override {
    params_ = ReasonerParams{};
    params_.sampler.gripper = planners::load_gripper_facts(param<std::string>("gripper_file"));
    params_.bin = planners::load_scene_facts(param<std::string>("scene")).bin;
    models_ = std::make_unique<grasping::GraspModels>(params_.sampler.gripper, param<std::string>("scene"));
    params_.yaw_samples = param<int>("yaw_samples");
    params_.grasps_checked = param<int>("grasps_checked");
    params_.sampler.friction = param<double>("friction");
    goal_ = make_writer<GoalPose>("goal", dds::QosProfile::state);
    service_ = make_service<ReasonRequest, ReasonReply>("reason", [this](const ReasonRequest& r) {
      if (state() != component::State::ACTIVE) throw std::runtime_error("pose_reasoner is not active");
      msg::require_object(r.object);
      const Eigen::Vector3d size = from_msg(r.object.box_size);
      if (!size.allFinite() || size.minCoeff() <= 0) throw std::invalid_argument("the object's box size must be positive");
      const GoalDecision d = reason_goal(from_msg(r.object.box_pose), size, models_->robot, models_->world,
                                         models_->hand, params_);
      ReasonReply rep;
      rep.goal.header = r.object.header;
      rep.goal.found = d.found;
      rep.goal.size = r.object.box_size;
      if (d.found) {
        rep.goal.pose = to_msg(d.goal.pose);
        rep.goal.face = d.goal.face;
        rep.goal.score = d.goal.score;
        rep.goal.rotation = d.goal.rotation_rad;
        for (const auto& g : d.goal.top_grasps) rep.goal.top_grasps.push_back(GraspPose{to_msg(g.tcp), g.width, g.score});
      }
      for (const auto& c : d.candidates)
        if (!c.rejected.empty()) rep.goal.rejected.push_back(RejectedPose{to_msg(c.pose), c.face, c.rejected});
      rep.status.ok = d.found;
      if (!d.found) rep.status.message = "no resting pose of the object is graspable";
      goal_->write(rep.goal);
      return rep;
    });
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_cleanup() override {
    service_.reset();
    goal_.reset();
    models_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_shutdown() override { return on_cleanup(); }

 private:
  ReasonerParams params_;
  std::unique_ptr<grasping::GraspModels> models_;
  std::unique_ptr<dds::Writer<GoalPose>> goal_;
  std::unique_ptr<dds::Service<ReasonRequest, ReasonReply>> service_;
};

}  // namespace exg::pose_reasoner

EXG_REGISTER_COMPONENT(exg::pose_reasoner::PoseReasoner, "pose_reasoner::PoseReasoner")
