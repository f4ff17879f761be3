// Another DDS reads and writes exgrasp's topics: a Fast DDS 2.9 relay built from idl/
// with fastddsgen (tests/interop/fastdds_relay.cpp) between exgrasp participants.
// Every sample crosses twice, Cyclone to Fast DDS and back, so each direction is
// checked, and what comes back must equal what went out, field for field.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>

#include "exg/msg/types.hpp"
#include "runtime/dds/reader.hpp"
#include "runtime/dds/writer.hpp"
#include "tests/integration/exg_cli.hpp"

namespace {

using namespace std::chrono_literals;
using exg::dds::Participant;
using exg::dds::QosProfile;
using exg::dds::Reader;
using exg::dds::Writer;
using exg::testing::Background;
using exg::testing::eventually;
using exg::testing::Launch;

std::string temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("exg_fastdds_" + std::to_string(getpid()) + "_" + name);
}

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The relay between `from` and `to`, for `type` (chatter or cloud); its output in `log`.
std::unique_ptr<Background> relay(const std::string& type, const std::string& from, const std::string& to,
                                  bool reliable, int participant_id, const std::string& log, bool report_acks = false) {
  std::vector<std::string> args{"--type", type, "--from", from, "--to", to, "--participant-id",
                                std::to_string(participant_id)};
  if (reliable) args.push_back("--reliable");
  if (report_acks) args.push_back("--report-acks");
  auto r = std::make_unique<Background>(std::string(FASTDDS_RELAY), args, log);
  EXPECT_TRUE(r->started());
  return r;
}

// Discovery both ways, on both sides: Cyclone matched the relay's reader and writer,
// and the relay's reader and writer matched Cyclone's (a volatile writer's sample
// written before that would be lost, however reliable).
template <class W, class R>
void wait_for_matches(const W& out, R& back, const std::string& log) {
  ASSERT_TRUE(out.wait_for_readers(1, 20s)) << text_of(log);
  ASSERT_TRUE(eventually([&] { return back.matched() >= 1; }, 20s)) << text_of(log);
  ASSERT_TRUE(eventually([&] {
    const std::string t = text_of(log);
    return t.find("reader matched 1\n") != std::string::npos && t.find("writer matched 1\n") != std::string::npos;
  }, 20s)) << text_of(log);
}

// Cyclone's reader of a writer it has just matched counts that writer's samples from
// the first heartbeat it hears: a sample that is still missing fragments then is taken
// for one written before the match and never repaired (seen with the relay as a cloud
// that "did not come back", with 50% of large datagrams dropped in a network namespace
// to make it happen at will). Fast DDS's first heartbeat can arrive before Cyclone has
// discovered the writer, and the next comes a heartbeat period later, so an empty cloud
// goes round until one comes back, and then the relay's writer must have been
// acknowledged (Cyclone acknowledges only in answer to a heartbeat).
void sync_with_relay(Writer<exg::msg::PointCloud>& out, Reader<exg::msg::PointCloud>& back, const std::string& log) {
  exg::msg::PointCloud probe;
  probe.header.frame_id = "probe";
  bool came_back = false;
  for (int attempt = 0; attempt < 20 && !came_back; ++attempt) {
    out.write(probe);
    came_back = eventually([&] {
      for (const auto& m : back.take())
        if (m.header.frame_id == "probe") return true;
      return false;
    }, 1s);
  }
  ASSERT_TRUE(came_back) << "no empty cloud came back in 20 tries\n" << text_of(log);
  ASSERT_TRUE(eventually([&] { return text_of(log).find("acknowledged") != std::string::npos; }, 10s))
      << "the relay's writer was never acknowledged\n" << text_of(log);
}

// A cloud as large as the fused one (~450 KB) with every field set.
exg::msg::PointCloud full_cloud(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  exg::msg::PointCloud c;
  c.header.stamp.sec = static_cast<int32_t>(seed);
  c.header.stamp.nanosec = 123456789u;
  c.header.frame_id = "world";
  c.points.resize(3 * 19000);
  c.normals.resize(c.points.size());
  for (auto& v : c.points) v = u(rng);
  for (auto& v : c.normals) v = u(rng);
  c.camera_origins = {{0.5, -0.4, 0.9}, {0.5, 0.4, 0.9}};
  return c;
}

TEST(FastDds, ChatterCrossesToFastDdsAndBackUnchanged) {
  Participant pp("fastdds_interop_test");
  Writer<exg::msg::Chatter> out(pp, "exg/interop/chatter_out", QosProfile::command);
  Reader<exg::msg::Chatter> back(pp, "exg/interop/chatter_back", QosProfile::command);
  const std::string log = temp("chatter.log");
  auto r = relay("chatter", "exg/interop/chatter_out", "exg/interop/chatter_back", true, 50, log);
  ASSERT_NO_FATAL_FAILURE(wait_for_matches(out, back, log));

  std::vector<exg::msg::Chatter> sent;
  for (int i = 0; i < 20; ++i) {
    exg::msg::Chatter m;
    m.header.stamp.sec = i;
    m.header.stamp.nanosec = 1000u * static_cast<uint32_t>(i);
    m.header.frame_id = "frame/" + std::to_string(i);
    m.count = 1000000007ull * static_cast<uint64_t>(i);
    m.sender = "fastdds_interop_test";
    m.text = std::string(static_cast<size_t>(i), 'x') + "é/ü";
    out.write(m);
    sent.push_back(m);
  }
  std::vector<exg::msg::Chatter> got;
  ASSERT_TRUE(eventually([&] {
    for (auto& m : back.take()) got.push_back(std::move(m));
    return got.size() >= sent.size();
  }, 20s)) << got.size() << " of " << sent.size() << " came back\n" << text_of(log);
  EXPECT_EQ(got, sent);
  r->stop();
  std::filesystem::remove(log);
}

TEST(FastDds, AFullPointCloudCrossesToFastDdsAndBackUnchanged) {
  Participant pp("fastdds_interop_test");
  Writer<exg::msg::PointCloud> out(pp, "exg/interop/points_out", QosProfile::command);
  Reader<exg::msg::PointCloud> back(pp, "exg/interop/points_back", QosProfile::command);
  const std::string log = temp("cloud.log");
  auto r = relay("cloud", "exg/interop/points_out", "exg/interop/points_back", true, 51, log, true);
  ASSERT_NO_FATAL_FAILURE(wait_for_matches(out, back, log));
  ASSERT_NO_FATAL_FAILURE(sync_with_relay(out, back, log));

  // One cloud at a time, each written once. A cloud is seven 64 kB datagrams; when
  // one is lost, Fast DDS repairs it when Cyclone answers the writer's next heartbeat,
  // which the relay sends every 100 ms (Fast DDS's default, 3 s, once made this test
  // look as if clouds were never delivered: see README's "Other DDS programs").
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const exg::msg::PointCloud sent = full_cloud(seed);
    std::optional<exg::msg::PointCloud> got;
    const auto t0 = std::chrono::steady_clock::now();
    out.write(sent);
    eventually([&] {
      for (auto& m : back.take())
        if (m.header.stamp.sec == sent.header.stamp.sec) got = std::move(m);
      return got.has_value();
    }, 10s);
    ASSERT_TRUE(got) << "cloud " << seed << " did not come back in 10 s\n" << text_of(log);
    EXPECT_TRUE(*got == sent) << "cloud " << seed << " differs";
    std::printf("cloud %u back in %.0f ms\n", seed,
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  r->stop();
  std::filesystem::remove(log);
}

// A keyed type (the key is the component's name): two instances, interleaved.
TEST(FastDds, KeyedHeartbeatsKeepTheirInstancesThroughFastDds) {
  Participant pp("fastdds_interop_test");
  Writer<exg::msg::Heartbeat> out(pp, "exg/interop/heartbeat_out", QosProfile::command);
  Reader<exg::msg::Heartbeat> back(pp, "exg/interop/heartbeat_back", QosProfile::command);
  const std::string log = temp("heartbeat.log");
  auto r = relay("heartbeat", "exg/interop/heartbeat_out", "exg/interop/heartbeat_back", true, 54, log);
  ASSERT_NO_FATAL_FAILURE(wait_for_matches(out, back, log));
  std::vector<exg::msg::Heartbeat> sent;
  for (int i = 0; i < 6; ++i) {
    exg::msg::Heartbeat h;
    h.component = i % 2 ? "ns/talker" : "listener";
    h.pid = 1000 + i;
    h.incarnation = 77;
    h.state = exg::msg::LifecycleStateId::ACTIVE;
    h.host = "host-a";
    out.write(h);
    sent.push_back(h);
  }
  std::vector<exg::msg::Heartbeat> got;
  ASSERT_TRUE(eventually([&] {
    for (auto& m : back.take()) got.push_back(std::move(m));
    return got.size() >= sent.size();
  }, 20s)) << got.size() << " of " << sent.size() << " came back\n" << text_of(log);
  // A take hands the samples over instance by instance: in order within each.
  std::stable_sort(got.begin(), got.end(), [](const auto& a, const auto& b) { return a.component < b.component; });
  std::stable_sort(sent.begin(), sent.end(), [](const auto& a, const auto& b) { return a.component < b.component; });
  EXPECT_EQ(got, sent);
  r->stop();
  std::filesystem::remove(log);
}

// exgrasp components on both sides of Fast DDS: the talker's chatter reaches the
// listener, and the sim's rendered clouds reach perception, only through the relays.
TEST(FastDds, ComponentsTalkThroughAFastDdsProgram) {
  const std::string chatter_log = temp("components_chatter.log"), cloud_log = temp("components_cloud.log");
  auto chatter = relay("chatter", "exg/chatter", "exg/fastdds/chatter", false, 52, chatter_log);
  auto cloud = relay("cloud", "exg/sim/points", "exg/fastdds/points", false, 53, cloud_log);
  Participant pp("fastdds_interop_test");
  Reader<exg::msg::Chatter> heard(pp, "exg/listener/heard", QosProfile::sensor, 64);
  Reader<exg::msg::ObjectEstimate> object(pp, "exg/perception/object", QosProfile::state);
  Launch system(std::string(EXG_SOURCE_DIR) + "/tests/interop/through_fastdds.yaml");

  bool from_talker = false;
  EXPECT_TRUE(eventually([&] {
    for (const auto& m : heard.take()) from_talker = from_talker || (m.sender == "talker" && m.text == "hello");
    return from_talker;
  }, 60s)) << text_of(chatter_log);

  std::optional<exg::msg::ObjectEstimate> estimate;
  EXPECT_TRUE(eventually([&] {
    for (auto& o : object.take()) estimate = std::move(o);
    return estimate.has_value();
  }, 90s)) << text_of(cloud_log);
  if (estimate) {
    EXPECT_GE(estimate->clusters, 1);
    EXPECT_GT(estimate->visible.size(), 300u);  // a box's visible faces, from a rendered cloud
    EXPECT_GT(estimate->box_size.x, 0.0);
  }
  EXPECT_NE(text_of(cloud_log).find("relayed 1\n"), std::string::npos);
  system.stop();
  for (const auto& f : {chatter_log, cloud_log}) std::filesystem::remove(f);
}

}  // namespace
