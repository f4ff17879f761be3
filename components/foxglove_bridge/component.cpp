// foxglove_bridge::FoxgloveBridge — the running system in Foxglove, live, over the
// Foxglove WebSocket protocol (ws://<address>:<port>, "Open connection" > "Foxglove
// WebSocket"). Every DDS topic discovery finds is advertised with its IDL schema and
// its messages passed on as their CDR bytes (omgidl/cdr, as in a recording); four
// channels in Foxglove's own schemas feed the 3-D panel: foxglove/points (the cameras'
// fused cloud), foxglove/completed (perception's completed surface), foxglove/scene
// (the fitted box, the goal pose and its grasps, the last planned path) and
// foxglove/tf (the arm's links).
// A slow client never slows the system: see runtime/foxglove/ws_server.hpp.
#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "components/foxglove_bridge/scene_messages.hpp"
#include "planners/robot_model.hpp"
#include "runtime/component/registry.hpp"
#include "runtime/foxglove/ws_server.hpp"
#include "runtime/graph/topic_tap.hpp"

namespace exg::foxglove_bridge {

using namespace exg::msg;
using component::CallbackReturn;

class FoxgloveBridge : public component::Component {
 public:
  explicit FoxgloveBridge(const component::ComponentOptions& o) : Component(o) {
    subscribes("exg/*");  // a viewer: every topic discovery shows it (the topics parameter narrows what it passes on)
    params().declare("port", int64_t{8765}, "TCP port of the WebSocket server (0: any free one, logged)", 0.0, 65535.0);
    params().declare("address", std::string("127.0.0.1"), "address to listen on (0.0.0.0: every interface)");
    params().declare("queue_depth", int64_t{8},
                     "messages per subscription waiting for a slow client; the oldest is dropped beyond", 1.0, 10000.0);
    params().declare("topics", std::vector<std::string>{}, "DDS topics to advertise (empty: every one)");
    params().declare("robot", std::string(planners::kRobotFile), "MJCF of the arm, for foxglove/tf");
    params().declare("gripper_file", std::string(planners::kGripperFile), "the gripper's facts");
  }

 protected:
  CallbackReturn on_activate() override {
    foxglove::ServerOptions so;
    so.address = param<std::string>("address");
    so.port = static_cast<uint16_t>(param<int>("port"));
    so.queue_depth = static_cast<std::size_t>(param<int>("queue_depth"));
    try {
      robot_ = std::make_unique<planners::RobotModel>(param<std::string>("robot"),
                                                      planners::load_gripper_facts(param<std::string>("gripper_file")));
      server_ = std::make_unique<foxglove::Server>(so, [this](const std::string& line) { log().info("{}", line); });
    } catch (const std::exception& e) {
      return fail(e.what());
    }
    log().info("Foxglove bridge on ws://{}:{}", so.address, server_->port());
    points_ = json_channel("foxglove/points", point_cloud_schema());
    completed_ = json_channel("foxglove/completed", point_cloud_schema());
    scene_ = json_channel("foxglove/scene", scene_update_schema());
    tf_ = json_channel("foxglove/tf", frame_transforms_schema());
    cloud_reader_ = make_reader<PointCloud>("exg/sim/points", dds::QosProfile::sensor, [this](dds::Borrowed<PointCloud>&& c) {
      if (server_->subscribed(points_)) send(points_, c->header.stamp, point_cloud(c->header.stamp, c->points));
    });
    object_reader_ = make_reader<ObjectEstimate>("exg/perception/object", dds::QosProfile::state, [this](const ObjectEstimate& o) {
      if (server_->subscribed(completed_)) send(completed_, o.header.stamp, point_cloud(o.header.stamp, o.completed));
      std::lock_guard lock(scene_mutex_);
      object_ = o;
      send_scene();
    });
    goal_reader_ = make_reader<GoalPose>("exg/pose_reasoner/goal", dds::QosProfile::state, [this](const GoalPose& g) {
      std::lock_guard lock(scene_mutex_);
      goal_ = g;
      send_scene();
    });
    // The motion planner's replies: the last path planned, as the TCP would follow it.
    plan_reader_ = make_reader<PlanReply>("exg/motion/plan/reply", dds::QosProfile::state, [this](const PlanReply& p) {
      if (!p.status.ok) return;
      std::vector<Eigen::Vector3d> tcp;
      for (const auto& segment : p.segments)
        for (const auto& point : segment.trajectory.points) {
          robot_->set(point.positions);  // the executor thread's alone
          tcp.push_back(robot_->tcp().translation());
        }
      std::lock_guard lock(scene_mutex_);
      path_ = std::move(tcp);
      send_scene();
    });
    state_reader_ = make_reader<RobotState>("exg/sim/robot_state", dds::QosProfile::sensor, [this](const RobotState& s) {
      if (!server_->subscribed(tf_)) return;
      robot_->set(s.positions, s.finger_width);  // the executor thread's alone
      send(tf_, s.header.stamp, frame_transforms(s.header.stamp, robot_->body_poses()));
    });
    stop_ = false;
    tap_thread_ = std::thread([this, wanted = param<std::vector<std::string>>("topics")] { pass_on_topics(wanted); });
    return CallbackReturn::SUCCESS;
  }

  CallbackReturn on_deactivate() override {
    stop_ = true;
    if (tap_thread_.joinable()) tap_thread_.join();
    cloud_reader_.reset();
    object_reader_.reset();
    goal_reader_.reset();
    plan_reader_.reset();
    state_reader_.reset();
    if (server_) {
      const auto s = server_->stats();
      log().info("Foxglove bridge stopping: {} message(s) sent, {} dropped for slow clients", s.sent, s.dropped);
    }
    server_.reset();
    robot_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_shutdown() override { return on_deactivate(); }

 private:
  uint32_t json_channel(const std::string& topic, const FoxgloveSchema& schema) {
    return server_->add_channel({topic, "json", schema.name, schema.jsonschema, "jsonschema"});
  }
  void send(uint32_t channel, const Time& stamp, const nlohmann::json& message) {
    const uint64_t ns = static_cast<uint64_t>(stamp.sec) * 1000000000ull + stamp.nanosec;
    server_->publish(channel, ns, message.dump());
  }
  void send_scene() {  // scene_mutex_ held
    if (object_ && server_->subscribed(scene_))
      send(scene_, object_->header.stamp, scene_update(*object_, goal_ ? &*goal_ : nullptr, path_));
  }

  // Every topic as it is on the wire, on a thread of its own: discovery's topics come
  // and go as channels, and each sample goes to the clients subscribed to its channel.
  void pass_on_topics(const std::vector<std::string>& wanted) {
    graph::TopicTap tap(
        participant(),
        [&](const std::string& t) { return wanted.empty() || std::find(wanted.begin(), wanted.end(), t) != wanted.end(); },
        64, [this](const std::string& w) { log().warn("{}", w); });
    std::map<std::string, uint32_t> channels;
    uint64_t dropped_logged = 0;
    auto next_log = std::chrono::steady_clock::now();
    try {
      while (!stop_) {
        for (const graph::TappedTopic* t : tap.subscribe_new())
          channels[t->name] = server_->add_channel({t->name, "cdr", t->type->name, t->type->idl, "omgidl"});
        for (const std::string& gone : tap.forget_gone()) {
          server_->remove_channel(channels.at(gone));
          channels.erase(gone);
        }
        tap.wait(std::chrono::milliseconds(50));
        // publish() queues for the channel's subscribers only: nothing to convert here.
        tap.take([&](const graph::TappedTopic& t, std::string_view cdr, int64_t published) {
          server_->publish(channels.at(t.name), static_cast<uint64_t>(published), cdr);
        });
        if (const auto now = std::chrono::steady_clock::now(); now >= next_log) {
          const auto s = server_->stats();
          if (s.dropped != dropped_logged)
            log().warn("{} message(s) dropped for slow Foxglove clients ({} in all)", s.dropped - dropped_logged, s.dropped);
          dropped_logged = s.dropped;
          next_log = now + std::chrono::seconds(10);
        }
      }
    } catch (const std::exception& e) {
      log().error("the bridge stopped passing topics on: {}", e.what());
    }
  }

  std::unique_ptr<planners::RobotModel> robot_;
  std::unique_ptr<foxglove::Server> server_;
  uint32_t points_ = 0, completed_ = 0, scene_ = 0, tf_ = 0;
  std::unique_ptr<dds::Reader<PointCloud>> cloud_reader_;
  std::unique_ptr<dds::Reader<ObjectEstimate>> object_reader_;
  std::unique_ptr<dds::Reader<GoalPose>> goal_reader_;
  std::unique_ptr<dds::Reader<PlanReply>> plan_reader_;
  std::unique_ptr<dds::Reader<RobotState>> state_reader_;
  std::mutex scene_mutex_;  // the scene's parts, as the readers' callbacks leave them
  std::optional<ObjectEstimate> object_;
  std::optional<GoalPose> goal_;
  std::vector<Eigen::Vector3d> path_;  // the TCP along the last plan
  std::atomic<bool> stop_{false};
  std::thread tap_thread_;
};

}  // namespace exg::foxglove_bridge

EXG_REGISTER_COMPONENT(exg::foxglove_bridge::FoxgloveBridge, "foxglove_bridge::FoxgloveBridge")
