// A recorded episode played back into perception alone reproduces its perception
// results: the perceive requests of an `exg eval --record` episode (each with the
// cloud the executive captured) are played into a system of one perception component,
// and its replies are, byte for byte, the replies recorded in the episode.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <sys/wait.h>

#include "runtime/bag/mcap_reader.hpp"
#include "runtime/dds/participant.hpp"
#include "tests/integration/exg_cli.hpp"
#include "tests/integration/foxglove_readers.hpp"

namespace {

using namespace std::chrono_literals;
using exg::testing::eventually;
using exg::testing::run_exg;

// The bytes of every message on `topic`, in file order.
std::vector<std::string> messages_on(const std::string& file, const std::string& topic) {
  exg::bag::McapReader r(file);
  std::vector<std::string> out;
  r.read([&](const exg::bag::McapMessage& m) {
    if (r.channels().at(m.channel_id).topic == topic) out.emplace_back(m.data);
    return true;
  });
  return out;
}

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(BagReplay, PerceptionAloneRepliesToARecordedEpisodeAsItDidInIt) {
  const std::string dir = std::filesystem::temp_directory_path() / ("exg_bag_replay_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string domain = std::to_string(exg::dds::Participant::domain_from_env());

  // One whole episode, recorded: reposer_mpc pushes seed 5's box and grasps it.
  const auto [rc, out] = run_exg("eval --episodes 1 --seed 5 --reposer mpc --domain-base " + domain + " --record " +
                                 dir + "/rec --out " + dir + "/results.jsonl");
  ASSERT_EQ(rc, 0) << out;
  const std::string episode = dir + "/rec/episode_5.mcap";
  ASSERT_NE(text_of(dir + "/results.jsonl").find("\"recording\":\"" + episode + "\""), std::string::npos);
  const auto requests = messages_on(episode, "exg/perception/perceive/request");
  const auto replies = messages_on(episode, "exg/perception/perceive/reply");
  ASSERT_GE(requests.size(), 1u);
  ASSERT_EQ(replies.size(), requests.size());
  EXPECT_GT(requests.front().size(), 100000u) << "a request carries the captured cloud";

  // Foxglove's readers read and decode every message of the whole episode.
  const auto report = exg::testing::foxglove_report(episode);
  EXPECT_TRUE(report["errors"].empty()) << report["errors"].dump(1);
  EXPECT_TRUE(report["closed"]);
  EXPECT_EQ(report["indexed"]["messages"], report["messages"]);
  for (const auto& [topic, t] : report["topics"].items()) EXPECT_EQ(t["decoded"], t["count"]) << topic;
  for (const char* topic : {"exg/sim/points", "exg/perception/object", "exg/sim/robot_state", "exg/sim/clock",
                            "exg/motion/plan/reply", "exg/reposer/propose/reply", "exg/sim/execute/request",
                            "exg/executive/run_episode/reply"})
    EXPECT_GE(report["topics"][topic]["count"].get<int>(), 1) << topic;
  EXPECT_EQ(report["topics"]["exg/sim/ground_truth"]["metadata"]["ground_truth"], "true");
  EXPECT_EQ(report["topics"]["exg/sim/points"]["first"]["header"]["frame_id"], "world");

  // Perception alone, on a domain of its own (and ours back however the test ends).
  setenv("EXG_DOMAIN", std::to_string(std::stoi(domain) + 70).c_str(), 1);
  struct RestoreDomain {
    std::string domain;
    ~RestoreDomain() { setenv("EXG_DOMAIN", domain.c_str(), 1); }
  } restore{domain};
  exg::testing::Launch perception(std::string(EXG_SOURCE_DIR) + "/tests/integration/perception_alone.yaml");
  ASSERT_TRUE(eventually([] { return run_exg("lifecycle get perception --timeout 1").second == "active\n"; }, 60s));
  const std::string replayed = dir + "/replayed.mcap";
  const std::string record_log = dir + "/record.log";
  exg::testing::Background recorder({"bag", "record", "exg/perception/perceive/reply", "-o", replayed}, record_log);
  ASSERT_TRUE(eventually([&] { return text_of(record_log).find("recording 1 topic(s)") != std::string::npos; }, 30s))
      << text_of(record_log);
  const auto [play_rc, played] = run_exg("bag play " + episode + " --topics exg/perception/perceive/request --wait 20");
  EXPECT_EQ(play_rc, 0) << played;
  // A chunk reaches the file at least every second.
  EXPECT_TRUE(eventually([&] { return messages_on(replayed, "exg/perception/perceive/reply").size() >= replies.size(); }, 60s));
  const int status = recorder.stop();  // SIGINT: the recorder closes the file properly
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text_of(record_log);
  {
    exg::bag::McapReader closed(replayed);
    closed.read([](const exg::bag::McapMessage&) { return true; });
    EXPECT_TRUE(closed.complete()) << "a recorder stopped with Ctrl-C writes the summary and footer";
  }

  const auto again = messages_on(replayed, "exg/perception/perceive/reply");
  ASSERT_EQ(again.size(), replies.size());
  for (std::size_t i = 0; i < replies.size(); ++i) EXPECT_TRUE(again[i] == replies[i]) << "reply " << i << " differs";
  std::filesystem::remove_all(dir);
}

}  // namespace
