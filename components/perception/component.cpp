// perception::Perception — the object from the fused cloud. Estimates on every
// cloud arriving on "points" (remap it; default exg/sim/points) while active and
// publishes the latest on exg/perception/object; serves exg/perception/perceive for
// a given cloud. Bad clouds get an error naming the problem; the component stays up.
#include "components/perception/perception.hpp"
#include "components/sim/depth_sensor.hpp"
#include "exg/msg/eigen.hpp"
#include "runtime/component/registry.hpp"
#include "exg/msg/validate.hpp"

namespace exg::perception {

using msg::PerceiveReply;
using msg::PerceiveRequest;
using msg::PointCloud;
using component::CallbackReturn;

class Perception : public component::Component {
 public:
  explicit Perception(const component::ComponentOptions& o) : Component(o) {
    publishes("object");
    subscribes("points");
    serves("perceive");
    auto& p = params();
    p.declare("scene", std::string(planners::kSceneFile), "MJCF of the scene, whose bin perception crops to");
    p.declare("wall_margin_m", 0.003, "points this close to a wall are wall", 0.0, 0.05);
    p.declare("floor_margin_m", 0.002, "points this close to the floor are floor", 0.0, 0.05);
    p.declare("cluster_tolerance_m", 0.012, "Euclidean clustering distance", 0.001, 0.1);
    p.declare("min_cluster_points", int64_t{60}, "smallest cluster that counts as an object", 1.0, 1e6);
    p.declare("max_points", int64_t{2000000}, "larger clouds are refused", 1.0, 1e8);
    p.declare("depth_sensor_file", std::string(EXG_SOURCE_DIR "/bringup/params/depth_sensor.yaml"),
              "the cameras' sensor model, which the margins follow (the sim's file)");
    p.declare("estimate_on_topic", true, "estimate every cloud that arrives on the points topic");
    live("estimate_on_topic");  // read for every cloud
    for (const char* threshold :
         {"wall_margin_m", "floor_margin_m", "cluster_tolerance_m", "min_cluster_points", "max_points"})
      live(threshold, [this] { read_thresholds(); });
  }

 protected:
  CallbackReturn on_configure() override {
    params_ = PerceptionParams{};
    params_.bin = planners::load_scene_facts(param<std::string>("scene")).bin;
    read_thresholds();
    const sim::DepthSensorModel sensor = sim::load_depth_sensor(param<std::string>("depth_sensor_file"));
    axial_noise_at_1m_m_ = sensor.enabled ? sensor.axial_noise_at_1m_m : 0.0;
    object_ = make_writer<msg::ObjectEstimate>("object", dds::QosProfile::state);
    service_ = make_service<PerceiveRequest, PerceiveReply>("perceive", [this](const PerceiveRequest& r) {
      if (state() != component::State::ACTIVE) throw std::runtime_error("perception is not active");
      if (r.cloud.points.empty() && !last_)
        throw PerceptionError("no cloud given and none received on " + resolve("points"));
      const msg::View<PointCloud> cloud = r.cloud.points.empty() ? *last_ : msg::Traits<PointCloud>::view(r.cloud);
      msg::require_cloud(cloud, "cloud");
      PerceiveReply rep;
      rep.object = estimate(cloud);
      rep.status.ok = true;
      object_->write(rep.object);
      return rep;
    });
    return CallbackReturn::SUCCESS;
  }

  CallbackReturn on_activate() override {
    // Clouds are kept where DDS received them (the last one until the next comes),
    // never copied: at 10 Hz a copy of each would be most of this process's work
    // when it does not estimate on the topic.
    points_ = make_reader<PointCloud>("points", dds::QosProfile::sensor, [this](dds::Borrowed<PointCloud>&& c) {
      last_ = std::move(c);
      if (!param<bool>("estimate_on_topic")) return;
      try {
        object_->write(estimate(*last_));
      } catch (const PerceptionError& e) {
        log().warn("cloud at {}.{:09d}: {}", last_->header.stamp.sec, last_->header.stamp.nanosec, e.what());
      }
    });
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_deactivate() override {
    last_.reset();  // before its reader: under shared memory its chunk is the reader's
    points_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_cleanup() override {
    last_.reset();
    service_.reset();
    object_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_shutdown() override {
    last_.reset();
    points_.reset();
    return on_cleanup();
  }

 private:
  // The thresholds a cloud is estimated with (live: the next cloud uses new values).
  void read_thresholds() {
    params_.wall_margin_m = param<double>("wall_margin_m");
    params_.floor_margin_m = param<double>("floor_margin_m");
    params_.cluster_tolerance_m = param<double>("cluster_tolerance_m");
    params_.min_cluster_points = param<int>("min_cluster_points");
    params_.max_points = static_cast<std::size_t>(param<int64_t>("max_points"));
  }

  msg::ObjectEstimate estimate(const msg::View<PointCloud>& cloud) {
    PerceptionParams p = params_;
    std::vector<Eigen::Vector3d> origins;
    for (const auto& o : cloud.camera_origins) origins.emplace_back(o.x, o.y, o.z);
    p.depth_sigma_m = depth_sigma_at_bin(axial_noise_at_1m_m_, origins, p.bin);
    const auto e = estimate_object(cloud.points, p);
    msg::ObjectEstimate m;
    m.header = cloud.header;
    m.visible = e.visible;
    m.visible_normals = e.visible_normals;
    m.completed = e.completed;
    m.completed_normals = e.completed_normals;
    m.box_pose = msg::to_msg(e.box_pose);
    m.box_size = {e.box_size.x(), e.box_size.y(), e.box_size.z()};
    m.fit_residual = e.fit_residual_m;
    m.method = e.method;
    m.floor_z = e.floor_z;
    m.clusters = e.clusters;
    return m;
  }

  PerceptionParams params_;
  double axial_noise_at_1m_m_ = 0;  // the sensor's; the noise at the bin follows from where the cloud's cameras are
  dds::Borrowed<PointCloud> last_;  // the last cloud received on the points topic
  std::unique_ptr<dds::Writer<msg::ObjectEstimate>> object_;
  std::unique_ptr<dds::Reader<PointCloud>> points_;
  std::unique_ptr<dds::Service<PerceiveRequest, PerceiveReply>> service_;
};

}  // namespace exg::perception

EXG_REGISTER_COMPONENT(exg::perception::Perception, "perception::Perception")
