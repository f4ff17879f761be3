// `exg bag record|info|play` against the talker demo, checked with readers nobody here
// wrote: Foxglove's @mcap/core and @foxglove/omgidl-serialization (tests/js, run with
// node) read and decode every message of the recordings.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <regex>

#include <nlohmann/json.hpp>

#include "runtime/bag/mcap_reader.hpp"
#include "runtime/dds/participant.hpp"
#include "tests/integration/exg_cli.hpp"
#include "tests/integration/foxglove_readers.hpp"

namespace {

using namespace std::chrono_literals;
using exg::testing::eventually;
using exg::testing::foxglove_report;
using exg::testing::run_exg;

std::size_t messages_in(const std::string& file) {
  exg::bag::McapReader r(file);
  std::size_t n = 0;
  r.read([&](const exg::bag::McapMessage&) { return ++n, true; });
  return n;
}

// What a running recorder has written so far: 0 also in the moment between its
// creating the file and writing MCAP's header, which the reader refuses.
std::size_t messages_so_far(const std::string& file) {
  try {
    return messages_in(file);
  } catch (const std::runtime_error&) {
    return 0;
  }
}

class Bag : public ::testing::Test {
 protected:
  exg::testing::Launch launch_{std::string(EXG_SOURCE_DIR) + "/bringup/talker_demo.yaml", {"rate_hz:=20"}};
  std::string dir_ = std::filesystem::temp_directory_path() / ("exg_bag_test_" + std::to_string(getpid()));

  void SetUp() override {
    ASSERT_TRUE(launch_.started());
    std::filesystem::create_directories(dir_);
    ASSERT_TRUE(eventually([] { return run_exg("lifecycle get talker --timeout 1").second == "active\n"; }, 30s));
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
};

TEST_F(Bag, ARecordingOfEveryTopicOpensInFoxglovesReaders) {
  const std::string file = dir_ + "/all.mcap";
  const auto [rc, out] = run_exg("bag record -a -o " + file + " --duration 3");
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("duration reached: "), std::string::npos) << out;

  const auto report = foxglove_report(file);
  EXPECT_TRUE(report["errors"].empty()) << report.dump(1);
  EXPECT_TRUE(report["closed"]) << report.dump(1);
  const auto& chatter = report["topics"]["exg/chatter"];
  EXPECT_EQ(chatter["type"], "exg::msg::Chatter");
  EXPECT_GE(chatter["count"].get<int>(), 20) << "3 s at 20 Hz";
  EXPECT_EQ(chatter["decoded"], chatter["count"]);
  EXPECT_EQ(chatter["first"]["text"], "hello");
  EXPECT_EQ(chatter["first"]["sender"], "talker");
  EXPECT_EQ(chatter["metadata"]["reliability"], "best_effort") << "the talker writes with the sensor profile";
  EXPECT_EQ(chatter["metadata"]["history"], "keep_last 1");
  EXPECT_GT(report["topics"].size(), 5u) << "heartbeats, lifecycle states, transition events, logs...";
  for (const auto& [topic, t] : report["topics"].items()) EXPECT_EQ(t["decoded"], t["count"]) << topic;
  // The indexed reader goes through the summary and the chunk indexes to every message.
  EXPECT_EQ(report["indexed"]["messages"], report["messages"]);
  EXPECT_EQ(report["indexed"]["statistics_messages"], report["messages"]);

  const auto [info_rc, info] = run_exg("bag info " + file);
  ASSERT_EQ(info_rc, 0) << info;
  EXPECT_NE(info.find("closed:      yes\n"), std::string::npos) << info;
  EXPECT_NE(info.find("(zstd)"), std::string::npos) << info;
  // Its line for exg/chatter: the type, the count, and the rate over the topic's own
  // span, (count - 1) / (last - first), here computed from the file itself (a talker's
  // 20 Hz arrive bunched on a loaded machine: the rate is the file's, not the timer's).
  std::smatch line;
  ASSERT_TRUE(std::regex_search(info, line, std::regex("exg/chatter +exg::msg::Chatter +" +
                                                       std::to_string(chatter["count"].get<int>()) +
                                                       " msgs +([0-9]+\\.[0-9]) Hz")))
      << info;
  uint64_t first = 0, last = 0;
  int n = 0;
  exg::bag::McapReader reader(file);
  reader.read([&](const exg::bag::McapMessage& m) {
    if (reader.channels().at(m.channel_id).topic != "exg/chatter") return true;
    if (n++ == 0) first = m.log_time;
    last = m.log_time;
    return true;
  });
  ASSERT_GT(n, 1);
  EXPECT_NEAR(std::stod(line[1]), (n - 1) / ((last - first) * 1e-9), 0.051) << info;
}

TEST_F(Bag, ARecorderKilledWithSigkillLeavesAFileThatReadsToItsLastChunk) {
  const std::string file = dir_ + "/killed.mcap";
  exg::testing::Background recorder({"bag", "record", "exg/chatter", "-o", file}, dir_ + "/record.log");
  ASSERT_TRUE(recorder.started());
  // A chunk is written at least every second; wait for a few of them to be on disk.
  ASSERT_TRUE(eventually([&] { return messages_so_far(file) >= 30; }, 30s));
  recorder.signal_and_wait(SIGKILL);

  const std::size_t ours = messages_in(file);
  const auto report = foxglove_report(file);
  EXPECT_TRUE(report["errors"].empty()) << report.dump(1);
  EXPECT_FALSE(report["closed"]);
  EXPECT_EQ(report["messages"].get<std::size_t>(), ours);
  EXPECT_EQ(report["topics"]["exg/chatter"]["decoded"].get<std::size_t>(), ours);
  const auto [rc, info] = run_exg("bag info " + file);
  EXPECT_EQ(rc, 0) << info;
  EXPECT_NE(info.find("closed:      no: the recorder did not finish it"), std::string::npos) << info;
}

// The chatter counts `exg topic echo` printed, in order.
std::vector<long> counts_in(const std::string& echo_output) {
  std::vector<long> out;
  const std::regex count("\ncount: (\\d+)\n");
  for (auto it = std::sregex_iterator(echo_output.begin(), echo_output.end(), count); it != std::sregex_iterator(); ++it)
    out.push_back(std::stol((*it)[1]));
  return out;
}

TEST_F(Bag, APlayedRecordingEchoesItsMessagesInOrder) {
  const std::string file = dir_ + "/chatter.mcap";
  {
    // Until 15 messages are on disk, however long discovery took; stopped as Ctrl-C would.
    exg::testing::Background recorder({"bag", "record", "exg/chatter", "-o", file}, dir_ + "/record.log");
    ASSERT_TRUE(eventually([&] { return messages_so_far(file) >= 15; }, 30s));
    const int status = recorder.stop();
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  const auto recorded = foxglove_report(file)["topics"]["exg/chatter"];
  ASSERT_GE(recorded["count"].get<int>(), 15);

  // Played onto a domain of its own, where no talker runs.
  const std::string domain = std::to_string(exg::dds::Participant::domain_from_env());
  setenv("EXG_DOMAIN", std::to_string(std::stoi(domain) + 70).c_str(), 1);
  struct RestoreDomain {
    std::string domain;
    ~RestoreDomain() { setenv("EXG_DOMAIN", domain.c_str(), 1); }
  } restore{domain};
  const std::string echo_log = dir_ + "/echo.log";
  exg::testing::Background echo({"topic", "echo", "exg/chatter", "-n", "10", "--wait", "20"}, echo_log);
  const auto [play_rc, played] = run_exg("bag play " + file + " --rate 2 --wait 20");
  ASSERT_EQ(play_rc, 0) << played;
  EXPECT_NE(played.find("playing 1 topic(s)"), std::string::npos) << played;
  const int status = echo.wait();
  std::ifstream in(echo_log);
  const std::string echoed{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << echoed;

  const auto counts = counts_in(echoed);
  ASSERT_EQ(counts.size(), 10u) << echoed;
  EXPECT_EQ(counts.front(), recorded["first"]["count"].get<long>()) << "the first recorded message comes first";
  for (std::size_t i = 1; i < counts.size(); ++i) EXPECT_EQ(counts[i], counts[i - 1] + 1) << echoed;
  EXPECT_NE(echoed.find("text: hello\n"), std::string::npos) << echoed;
}

}  // namespace
