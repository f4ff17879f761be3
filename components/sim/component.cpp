// sim::Sim — the simulated world on DDS. Serves exg/sim/{reset,capture,execute};
// publishes exg/sim/points (also at publish_rate_hz while active),
// exg/sim/robot_state, exg/sim/clock, and exg/sim/ground_truth (for the evaluator
// only: at each reset, every state_period_s of sim time while a command runs, and
// after it, so the evaluator can judge a hold all the way through). The physics only advance while a command runs, as fast as the CPU allows
// unless real_time is set.

#include "components/sim/cloud.hpp"
#include "components/sim/commands.hpp"
#include "components/sim/depth_noise.hpp"
#include "planners/scene_facts.hpp"
#include "runtime/component/registry.hpp"

namespace exg::sim {

using namespace exg::msg;
using component::CallbackReturn;

namespace {

Time to_time(double t) {
  const auto ns = static_cast<int64_t>(t * 1e9);
  return Time{static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000)};
}

msg::RobotState to_msg(const RobotStateData& s) {
  msg::RobotState m;
  m.header = {to_time(s.time), "world"};
  std::copy(s.q.begin(), s.q.end(), m.positions.begin());
  std::copy(s.qd.begin(), s.qd.end(), m.velocities.begin());
  m.ee_pose.position = {s.ee_position[0], s.ee_position[1], s.ee_position[2]};
  m.ee_pose.orientation = {s.ee_quaternion[1], s.ee_quaternion[2], s.ee_quaternion[3], s.ee_quaternion[0]};
  m.finger_width = s.finger_width;
  m.gripper_force = s.gripper_force;
  m.wrist_force = {s.wrist_force[0], s.wrist_force[1], s.wrist_force[2]};
  return m;
}


}  // namespace

class Sim : public component::Component {
 public:
  explicit Sim(const component::ComponentOptions& o) : Component(o) {
    for (const char* t : {"points", "robot_state", "clock", "ground_truth"}) publishes(t);
    for (const char* s : {"reset", "capture", "execute"}) serves(s);
    auto& p = params();
    p.declare("scene", std::string(planners::kSceneFile), "MJCF of the scene");
    p.declare("gripper_file", std::string(planners::kGripperFile), "the gripper's facts");
    p.declare("camera_width", int64_t{640}, "pixels across each depth image", 16.0, 1280.0);
    p.declare("camera_height", int64_t{480}, "pixels down each depth image", 16.0, 960.0);
    p.declare("cameras", std::vector<std::string>{}, "cameras to render (empty: all of the scene's)");
    p.declare("depth_sensor_file", std::string(EXG_SOURCE_DIR "/bringup/params/depth_sensor.yaml"),
              "the depth sensor model (noise, missing pixels, calibration error); depth_perfect.yaml for none");
    p.declare("voxel_m", 0.005, "voxel grid leaf of the fused cloud (0: no downsampling)", 0.0, 0.1);
    p.declare("publish_rate_hz", 1.0, "clouds per second on exg/sim/points while active (0: only on capture)", 0.0, 30.0);
    p.declare("real_time", false, "pace the physics to the wall clock while executing");
    p.declare("state_period_s", 0.02, "robot state is published this often in sim time while executing", 0.002, 1.0);
    p.declare("idle_state_rate_hz", 10.0, "robot state and clock per second while no command runs", 0.1, 100.0);
    p.declare("max_push_force_N", 40.0, "default contact-force limit of a push", 1.0, 500.0);
    p.declare("settle_s", 0.3, "physics time after a reset for the box to come to rest", 0.0, 5.0);
    p.declare("box_size_x", std::vector<double>{0.10, 0.25}, "range of the box's x edge (m)", 0.0, 0.5);
    p.declare("box_size_y", std::vector<double>{0.10, 0.25}, "range of the box's y edge (m)", 0.0, 0.5);
    p.declare("box_size_z", std::vector<double>{0.03, 0.07}, "range of the box's height (m)", 0.0, 0.5);
    p.declare("density", std::vector<double>{50.0, 170.0}, "range of the box's density (kg/m^3)", 1.0, 20000.0);
    p.declare("friction", std::vector<double>{0.3, 0.8}, "range of the table and bin friction", 0.0, 5.0);
    p.declare("wall_probability", 0.5, "share of boxes placed against a bin wall", 0.0, 1.0);
  }

 protected:
  CallbackReturn on_configure() override {
    ranges_ = EpisodeRanges{};
    for (const auto& [name, range] : kRangeParameters) {
      const auto v = param<std::vector<double>>(name);
      if (v.size() != 2 || v[0] > v[1]) return fail(std::string("parameter '") + name + "' must be [min, max]");
      ranges_.*range = {v[0], v[1]};
    }
    ranges_.wall_probability = param<double>("wall_probability");
    sensor_ = load_depth_sensor(param<std::string>("depth_sensor_file"));
    bin_ = planners::load_scene_facts(param<std::string>("scene")).bin;
    world_ = std::make_unique<World>(param<std::string>("scene"),
                                     planners::load_gripper_facts(param<std::string>("gripper_file")));
    cameras_ = std::make_unique<DepthCameras>(world_->model(), param<int>("camera_width"), param<int>("camera_height"),
                                              param<std::vector<std::string>>("cameras"));
    world_->reset(sample_episode(0, ranges_, bin_), param<double>("settle_s"));
    points_ = make_writer<PointCloud>("points", dds::QosProfile::sensor);
    state_ = make_writer<msg::RobotState>("robot_state", dds::QosProfile::sensor);
    clock_ = make_writer<SimClock>("clock", dds::QosProfile::sensor);
    // Deep: a command publishes a burst of samples, and a reliable writer that kept
    // only the last would drop those a slow reader had not yet acknowledged.
    truth_ = make_writer<GroundTruth>("ground_truth", dds::QosProfile::state, 4096);
    reset_srv_ = make_service<ResetRequest, ResetReply>("reset", [this](const ResetRequest& r) { return reset(r); });
    capture_srv_ = make_service<CaptureRequest, CaptureReply>("capture", [this](const CaptureRequest&) {
      require_active();
      CaptureReply rep;
      rep.cloud = capture();
      points_->write(rep.cloud);
      rep.status.ok = true;
      return rep;
    });
    execute_srv_ =
        make_service<ExecuteRequest, ExecuteReply>("execute", [this](const ExecuteRequest& r) { return execute(r); });
    log().info("scene loaded: {} cameras at {}x{}", cameras_->names().size(), param<int>("camera_width"),
               param<int>("camera_height"));
    return CallbackReturn::SUCCESS;
  }

  CallbackReturn on_activate() override {
    publish_state();
    const double rate = param<double>("publish_rate_hz");
    if (rate > 0)
      timer_ = executor().add_timer(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate)),
                                    [this] { points_->write(capture()); });
    state_timer_ = executor().add_timer(
        std::chrono::nanoseconds(static_cast<int64_t>(1e9 / param<double>("idle_state_rate_hz"))),
        [this] { publish_state(); });
    return CallbackReturn::SUCCESS;
  }

  CallbackReturn on_deactivate() override {
    stop_timers();
    return CallbackReturn::SUCCESS;
  }

  CallbackReturn on_cleanup() override {
    release();
    return CallbackReturn::SUCCESS;
  }

  CallbackReturn on_shutdown() override {
    stop_timers();
    release();
    return CallbackReturn::SUCCESS;
  }

 private:
  void stop_timers() {
    for (uint64_t* t : {&timer_, &state_timer_}) {
      if (*t) executor().remove(*t);
      *t = 0;
    }
  }

  void release() {
    reset_srv_.reset();
    capture_srv_.reset();
    execute_srv_.reset();
    points_.reset();
    state_.reset();
    clock_.reset();
    truth_.reset();
    cameras_.reset();
    world_.reset();
  }

  void require_active() const {
    if (state() != component::State::ACTIVE)
      throw std::runtime_error("the sim is not active (it is " + std::string(component::to_string(state())) + ")");
  }

  PointCloud capture() {
    CloudOptions o;
    o.bin = bin_;
    o.voxel_m = param<double>("voxel_m");
    o.register_cameras = sensor_.miscalibrated();
    const auto images = sense(cameras_->render(world_->data()), sensor_, world_->episode().seed, world_->time());
    const FusedCloud fused = fuse_cloud(images, o);
    PointCloud pc;
    pc.header = {to_time(world_->time()), "world"};
    pc.points = fused.xyz;
    for (const auto& c : fused.camera_origins) pc.camera_origins.push_back({c[0], c[1], c[2]});
    return pc;
  }

  void publish_state() {
    state_->write(to_msg(world_->robot_state()));
    clock_->write(SimClock{to_time(world_->time())});
  }

  void publish_truth() {
    const BoxTruth b = world_->box_truth();
    const EpisodeSpec& e = world_->episode();
    GroundTruth t;
    t.header = {to_time(world_->time()), "world"};
    t.seed = e.seed;
    t.sample_index = truth_index_++;
    t.box_pose.position = {b.position[0], b.position[1], b.position[2]};
    t.box_pose.orientation = {b.quaternion[1], b.quaternion[2], b.quaternion[3], b.quaternion[0]};
    t.box_size = {b.size[0], b.size[1], b.size[2]};
    t.box_mass = b.mass;
    t.friction = e.friction;
    t.placement = e.placement;
    t.floor_z = world_->floor_z();
    t.box_between_pads = world_->box_between_fingers();
    truth_->write(t);
  }

  ResetReply reset(const ResetRequest& r) {
    require_active();
    world_->reset(sample_episode(r.seed, ranges_, bin_), param<double>("settle_s"));
    truth_index_ = 0;
    publish_state();
    publish_truth();
    log().info("episode {}: {}", r.seed, world_->episode().placement);
    ResetReply rep;
    rep.status.ok = true;
    rep.seed = r.seed;
    rep.sim_time = to_time(world_->time());
    return rep;
  }

  ExecuteReply execute(const ExecuteRequest& r) {
    require_active();
    ExecOptions o;
    o.real_time = param<bool>("real_time");
    o.observe_period_s = param<double>("state_period_s");
    // The gripper's width through the command, as its driver would report it.
    double min_width = world_->robot_state().finger_width, max_width = min_width;
    o.observer = [&] {
      publish_state();
      publish_truth();
      const double w = world_->robot_state().finger_width;
      min_width = std::min(min_width, w);
      max_width = std::max(max_width, w);
    };
    ExecResult result;
    switch (r.kind) {
      case ExecuteKind::EXECUTE_TRAJECTORY: {
        std::vector<TrajectoryPoint> pts;
        for (const auto& p : r.trajectory.points) {
          TrajectoryPoint t;
          t.time_from_start = p.time_from_start;
          std::copy(p.positions.begin(), p.positions.end(), t.positions.begin());
          std::copy(p.velocities.begin(), p.velocities.end(), t.velocities.begin());
          t.has_velocities = r.trajectory.has_velocities;
          pts.push_back(t);
        }
        if (r.trajectory.goal_tolerance > 0) o.goal_tolerance_rad = r.trajectory.goal_tolerance;
        result = run_trajectory(*world_, pts, o);
        break;
      }
      case ExecuteKind::EXECUTE_PUSH: {
        const double dir[3] = {r.push.direction.x, r.push.direction.y, r.push.direction.z};
        o.max_contact_force_N = r.push.max_force > 0 ? r.push.max_force : param<double>("max_push_force_N");
        result = run_push(*world_, dir, r.push.distance, r.push.speed, o);
        break;
      }
      case ExecuteKind::EXECUTE_GRIPPER:
        result = run_gripper(*world_, r.gripper.width, r.gripper.force > 0 ? r.gripper.force : world_->gripper().grip_force_N, o);
        break;
      default:
        throw std::invalid_argument("unknown execute kind " + std::to_string(static_cast<int>(r.kind)));
    }
    publish_state();
    publish_truth();
    if (result.abort_reason.rfind("invalid: ", 0) == 0) throw std::invalid_argument(result.abort_reason.substr(9));
    ExecuteReply rep;
    rep.status.ok = result.ok;
    rep.status.message = result.abort_reason;
    rep.abort_reason = result.abort_reason;
    rep.final_state = to_msg(world_->robot_state());
    rep.sim_duration = result.sim_duration_s;
    rep.max_contact_force = result.max_contact_force_N;
    rep.min_finger_width = std::min(min_width, rep.final_state.finger_width);
    rep.max_finger_width = std::max(max_width, rep.final_state.finger_width);
    return rep;
  }

  EpisodeRanges ranges_;
  planners::BinInside bin_{};  // models/scene.xml's, where episodes are sampled
  DepthSensorModel sensor_;
  std::unique_ptr<World> world_;
  std::unique_ptr<DepthCameras> cameras_;
  std::unique_ptr<dds::Writer<PointCloud>> points_;
  std::unique_ptr<dds::Writer<msg::RobotState>> state_;
  std::unique_ptr<dds::Writer<SimClock>> clock_;
  std::unique_ptr<dds::Writer<GroundTruth>> truth_;
  std::unique_ptr<dds::Service<ResetRequest, ResetReply>> reset_srv_;
  std::unique_ptr<dds::Service<CaptureRequest, CaptureReply>> capture_srv_;
  std::unique_ptr<dds::Service<ExecuteRequest, ExecuteReply>> execute_srv_;
  uint64_t timer_ = 0, state_timer_ = 0;
  uint32_t truth_index_ = 0;  // of the episode's ground-truth samples
};

}  // namespace exg::sim

EXG_REGISTER_COMPONENT(exg::sim::Sim, "sim::Sim")
