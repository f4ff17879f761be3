// The Foxglove bridge (`exg view`) on a live DDS domain, checked with Foxglove's own
// client (@foxglove/ws-protocol, tests/js/check_bridge.mjs): serverInfo, every topic
// advertised with its IDL schema and decoded from it, the 3-D panel's channels in
// Foxglove's schemas, and a client too slow for the data losing the oldest messages
// (and told so) while the bridge goes on serving the others.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "exg/msg/types.hpp"
#include "runtime/dds/participant.hpp"
#include "runtime/dds/writer.hpp"
#include "tests/integration/exg_cli.hpp"
#include "tests/integration/foxglove_readers.hpp"
#include "tests/support/scratch.hpp"

namespace {

using namespace std::chrono_literals;
using exg::testing::Background;
using exg::testing::eventually;
using exg::testing::foxglove_client;
using exg::testing::scratch;
using json = nlohmann::json;

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const json* channel(const json& report, const std::string& topic) {
  for (const auto& c : report["channels"])
    if (c["topic"] == topic) return &c;
  return nullptr;
}

// What perception, the pose reasoner and the sim would publish, written here so that
// the test knows what the 3-D panel's channels must carry.
struct SceneSource {
  explicit SceneSource(exg::dds::Participant& pp)
      : points(pp, "exg/sim/points", exg::dds::QosProfile::sensor),
        object(pp, "exg/perception/object", exg::dds::QosProfile::state),
        goal(pp, "exg/pose_reasoner/goal", exg::dds::QosProfile::state),
        state(pp, "exg/sim/robot_state", exg::dds::QosProfile::sensor),
        plan(pp, "exg/motion/plan/reply", exg::dds::QosProfile::state),
        thread([this] {
          exg::msg::PointCloud cloud;
          cloud.header.stamp = {12, 500};
          for (int i = 0; i < kPoints; ++i) cloud.points.insert(cloud.points.end(), {0.5f + 0.001f * i, 0.0f, 0.1f});
          exg::msg::ObjectEstimate o;
          o.header.stamp = {12, 500};
          o.completed = {0.5f, 0.0f, 0.1f, 0.6f, 0.0f, 0.1f};
          o.box_pose.position = {0.5, 0.0, 0.05};
          o.box_pose.orientation.w = 1;
          o.box_size = {0.2, 0.12, 0.05};
          exg::msg::GoalPose g;
          g.found = true;
          g.pose = o.box_pose;
          g.size = o.box_size;
          g.top_grasps.push_back({o.box_pose, 0.05, 1.0});
          exg::msg::RobotState s;
          s.header.stamp = {12, 500};
          s.positions = {0.0, -0.7854, 0.0, -2.3562, 0.0, 1.5708, 0.7854};
          s.finger_width = 0.08;
          exg::msg::PlanReply p;  // a path of three points: home, then two joints turned
          p.status.ok = true;
          p.segments.resize(1);
          for (double turn : {0.0, 0.2, 0.4}) {
            exg::msg::TrajectoryPoint point;
            point.positions = s.positions;
            point.positions[0] += turn;
            p.segments[0].trajectory.points.push_back(point);
          }
          while (!stop) {
            points.write(cloud);
            object.write(o);
            goal.write(g);
            state.write(s);
            plan.write(p);
            std::this_thread::sleep_for(100ms);  // a sensor's period, not a wait for anything
          }
        }) {}
  ~SceneSource() {
    stop = true;
    thread.join();
  }
  static constexpr int kPoints = 1000;
  exg::dds::Writer<exg::msg::PointCloud> points;
  exg::dds::Writer<exg::msg::ObjectEstimate> object;
  exg::dds::Writer<exg::msg::GoalPose> goal;
  exg::dds::Writer<exg::msg::RobotState> state;
  exg::dds::Writer<exg::msg::PlanReply> plan;
  std::atomic<bool> stop{false};
  std::thread thread;
};

TEST(Bridge, AFoxgloveClientSeesEveryTopicTheSceneAndWhatASlowOneLost) {
  // Two talkers: greetings at 20 Hz, and 64 KiB messages at 200 Hz (12.8 MB/s: more
  // than a stalled client's socket buffers hold in a few seconds).
  const std::string launch = scratch("talkers.yaml");
  std::ofstream(launch) << "launch:\n  - container:\n      name: bridge_test_talkers\n      components:\n"
                           "        - {type: demo::Talker, name: talker, state: active, params: {rate_hz: 20, text: hello},"
                           " remaps: {chatter: exg/chatter}}\n"
                           "        - {type: demo::Talker, name: bulk, state: active, params: {rate_hz: 200, text: "
                        << std::string(64 * 1024, 'x') << "}, remaps: {chatter: exg/bulk}}\n";
  Background talkers({"launch", launch}, scratch("talkers.log"));
  exg::dds::Participant pp("bridge_test");
  SceneSource scene(pp);

  const int port = 20000 + exg::dds::Participant::domain_from_env();
  const std::string log = scratch("view.log");
  auto view = std::make_unique<Background>(std::vector<std::string>{"view", "--port", std::to_string(port)}, log);
  ASSERT_TRUE(eventually([&] { return text_of(log).find("Foxglove bridge on ws://") != std::string::npos; }, 60s))
      << text_of(log);
  const std::string url = "ws://127.0.0.1:" + std::to_string(port);

  const json r = foxglove_client(url, "--topic exg/chatter --topic foxglove/points --topic foxglove/scene "
                                      "--topic foxglove/tf --count 10 --timeout 60");
  ASSERT_FALSE(r.contains("error")) << r.dump(1) << "\n" << text_of(log);
  EXPECT_EQ(r["server"], "exgrasp");
  // Every DDS topic with its IDL, decoded from it as Foxglove decodes it.
  const json* chatter = channel(r, "exg/chatter");
  ASSERT_NE(chatter, nullptr) << r.dump(1);
  EXPECT_EQ((*chatter)["encoding"], "cdr");
  EXPECT_EQ((*chatter)["schemaEncoding"], "omgidl");
  EXPECT_EQ((*chatter)["schemaName"], "exg::msg::Chatter");
  ASSERT_EQ(r["messages"]["exg/chatter"].size(), 10u);
  const json& first = r["messages"]["exg/chatter"][0]["message"];
  const json& second = r["messages"]["exg/chatter"][1]["message"];
  EXPECT_EQ(first["text"], "hello");
  EXPECT_EQ(first["sender"], "talker");
  EXPECT_LT(std::stoull(first["count"].get<std::string>()), std::stoull(second["count"].get<std::string>()));
  EXPECT_NE(channel(r, "exg/heartbeat"), nullptr) << "the system's own topics too";
  // The 3-D panel's channels, in Foxglove's schemas.
  for (const auto& [topic, schema] : std::map<std::string, std::string>{{"foxglove/points", "foxglove.PointCloud"},
                                                                        {"foxglove/scene", "foxglove.SceneUpdate"},
                                                                        {"foxglove/tf", "foxglove.FrameTransforms"}}) {
    const json* c = channel(r, topic);
    ASSERT_NE(c, nullptr) << topic;
    EXPECT_EQ((*c)["schemaName"], schema);
    EXPECT_EQ((*c)["encoding"], "json");
    EXPECT_EQ((*c)["schemaEncoding"], "jsonschema");
    ASSERT_EQ(r["messages"][topic].size(), 10u) << topic;
  }
  const json& cloud = r["messages"]["foxglove/points"][0]["message"];
  EXPECT_EQ(cloud["frame_id"], "world");
  EXPECT_EQ(cloud["point_stride"], 12);
  EXPECT_EQ(cloud["fields"].size(), 3u);
  EXPECT_EQ(cloud["data"]["base64_bytes"], 12 * SceneSource::kPoints);
  EXPECT_EQ(r["messages"]["foxglove/points"][0]["timestamp"], "12000000500") << "the cloud's own stamp, in ns";
  // The scene: the box, the goal with its grasp, and the planned path of the TCP (the
  // last of the client's ten: the first may come before the bridge has heard a plan).
  const json& entities = r["messages"]["foxglove/scene"].back()["message"]["entities"];
  ASSERT_EQ(entities.size(), 3u) << entities.dump();
  EXPECT_EQ(entities[0]["id"], "fitted_box");
  EXPECT_EQ(entities[0]["cubes"][0]["size"]["x"], 0.2);
  EXPECT_EQ(entities[1]["id"], "goal");
  EXPECT_EQ(entities[1]["arrows"].size(), 1u) << "one grasp at the goal";
  EXPECT_EQ(entities[2]["id"], "planned_path");
  ASSERT_EQ(entities[2]["lines"].size(), 1u);
  ASSERT_EQ(entities[2]["lines"][0]["points"].size(), 3u);
  EXPECT_NE(entities[2]["lines"][0]["points"][0], entities[2]["lines"][0]["points"][2]) << "the TCP moved";
  std::set<std::string> frames;
  for (const auto& t : r["messages"]["foxglove/tf"][0]["message"]["transforms"]) frames.insert(t["child_frame_id"]);
  EXPECT_TRUE(frames.count("link1") && frames.count("hand") && frames.count("left_finger")) << r["messages"]["foxglove/tf"];

  // A client that reads nothing for 4 s while 12.8 MB/s are due to it: the bridge drops
  // its oldest and says so; the client then gets messages again.
  const json slow = foxglove_client(url, "--topic exg/bulk --count 1 --stall 4 --timeout 60");
  ASSERT_FALSE(slow.contains("error")) << slow.dump(1) << "\n" << text_of(log);
  bool told = false;
  for (const auto& s : slow["statuses"])
    told = told || (s["level"] == 1 && s["message"].get<std::string>().find("dropped") != std::string::npos &&
                    s["message"].get<std::string>().find("exg/bulk") != std::string::npos);
  EXPECT_TRUE(told) << slow["statuses"].dump(1);
  EXPECT_EQ(slow["messages"]["exg/bulk"].size(), 1u);
  // Meanwhile the others were served: a new client gets the greetings at once.
  const json after = foxglove_client(url, "--topic exg/chatter --count 1 --timeout 30");
  EXPECT_FALSE(after.contains("error")) << after.dump(1);

  ASSERT_EQ(view->stop(), 0) << text_of(log);
  const std::string said = text_of(log);
  std::smatch counted;
  ASSERT_TRUE(std::regex_search(said, counted, std::regex("(\\d+) dropped for slow clients"))) << said;
  EXPECT_GT(std::stoi(counted[1]), 0) << "the slow client's losses are counted\n" << said;
  std::filesystem::remove(launch);
}

}  // namespace
