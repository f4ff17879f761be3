// grasping::Grasping — grasp detection over DDS. Serves exg/grasping/detect_planar
// (the planar baseline that certifies an episode starts ungraspable) and
// exg/grasping/detect_6dof (the antipodal sampler), both on perception's estimate.
#include "components/grasping/antipodal.hpp"
#include "exg/msg/eigen.hpp"
#include "components/grasping/planar.hpp"
#include "runtime/component/registry.hpp"
#include "exg/msg/validate.hpp"

namespace exg::grasping {

using namespace exg::msg;
using component::CallbackReturn;

class Grasping : public component::Component {
 public:
  explicit Grasping(const component::ComponentOptions& o) : Component(o) {
    serves("detect_planar");
    serves("detect_6dof");
    params().declare("gripper_file", std::string(planners::kGripperFile), "the gripper's facts");
    params().declare("friction", 0.5, "friction coefficient of the friction-cone test", 0.0, 5.0);
    params().declare("depth_m", 0.02, "planar grasps: fingertips this far below the local top", 0.0, 0.1);
    params().declare("centres", int64_t{150}, "planar grasps: candidate centres", 1.0, 100000.0);
    params().declare("angles", int64_t{18}, "planar grasps: candidate angles in [0, pi)", 1.0, 360.0);
    params().declare("samples", int64_t{300}, "6-DoF grasps: first contacts drawn", 1.0, 100000.0);
  }

 protected:
  CallbackReturn on_configure() override {
    planar_ = PlanarParams{};
    try {
      planar_.gripper = planners::load_gripper_facts(param<std::string>("gripper_file"));
    } catch (const std::exception& e) {
      return fail("gripper_file: " + std::string(e.what()));
    }
    planar_.friction = param<double>("friction");
    planar_.depth_m = param<double>("depth_m");
    planar_.centres = param<int>("centres");
    planar_.angles = param<int>("angles");
    service_ = make_service<DetectPlanarRequest, DetectPlanarReply>("detect_planar", [this](const DetectPlanarRequest& r) {
      if (state() != component::State::ACTIVE) throw std::runtime_error("grasping is not active");
      msg::require_object(r.object);
      if (r.object.visible.empty()) throw std::invalid_argument("the object has no visible points");
      DetectPlanarReply rep;
      for (const auto& g : detect_planar_grasps(r.object.visible, r.object.visible_normals, r.object.floor_z, planar_))
        rep.grasps.push_back(msg::PlanarGrasp{{g.centre.x(), g.centre.y(), g.centre.z()}, g.angle, g.depth, g.width, g.score});
      rep.status.ok = true;
      return rep;
    });
    models_ = std::make_unique<GraspModels>(planar_.gripper);
    antipodal_ = AntipodalParams{};
    antipodal_.gripper = planar_.gripper;
    antipodal_.friction = planar_.friction;
    antipodal_.samples = param<int>("samples");
    six_dof_ = make_service<Detect6DofRequest, Detect6DofReply>("detect_6dof", [this](const Detect6DofRequest& r) {
      if (state() != component::State::ACTIVE) throw std::runtime_error("grasping is not active");
      msg::require_object(r.object);
      if (r.object.completed.empty()) throw std::invalid_argument("the object has no completed points");
      auto& m = *models_;
      m.world.set_object({from_msg(r.object.box_pose), from_msg(r.object.box_size)});
      Detect6DofReply rep;
      for (const auto& g : sample_antipodal_grasps(r.object.completed, r.object.completed_normals, m.hand, m.world, antipodal_))
        rep.grasps.push_back(GraspPose{to_msg(g.tcp), g.width, g.score});
      m.world.clear_object();
      rep.status.ok = true;
      return rep;
    });
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_cleanup() override {
    service_.reset();
    six_dof_.reset();
    models_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_shutdown() override { return on_cleanup(); }

 private:
  PlanarParams planar_;
  AntipodalParams antipodal_;
  std::unique_ptr<GraspModels> models_;
  std::unique_ptr<dds::Service<DetectPlanarRequest, DetectPlanarReply>> service_;
  std::unique_ptr<dds::Service<Detect6DofRequest, Detect6DofReply>> six_dof_;
};

}  // namespace exg::grasping

EXG_REGISTER_COMPONENT(exg::grasping::Grasping, "grasping::Grasping")
