// The demo system in separate processes, driven through the real `exg` CLI:
// launch, echo, hz, swap at runtime, SIGKILL a container and watch the lifecycle
// manager report the loss and restore the respawned component.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <cstdio>
#include <spawn.h>
#include <sys/wait.h>

#include "runtime/dds/participant.hpp"
#include "runtime/dds/reader.hpp"
#include "tests/integration/exg_cli.hpp"

namespace {

using namespace std::chrono_literals;
using namespace exg::msg;

struct Result {
  int rc;
  std::string out;
};

Result exg(const std::string& args) {
  auto [rc, out] = exg::testing::run_exg(args);
  return {rc, out};
}

using exg::testing::eventually;

class Demo : public ::testing::Test {
 protected:
  exg::testing::Launch launch_{std::string(EXG_SOURCE_DIR) + "/bringup/talker_demo.yaml", {"rate_hz:=20"}};
  void SetUp() override { ASSERT_TRUE(launch_.started()); }
};

TEST_F(Demo, EchoSwapKillRestore) {
  // Brought up by the lifecycle manager.
  ASSERT_TRUE(eventually([] { return exg("lifecycle get listener --timeout 1").out == "active\n"; }, 30s))
      << exg("lifecycle list").out;
  ASSERT_TRUE(eventually([] { return exg("lifecycle get talker --timeout 1").out == "active\n"; }, 10s));

  const auto list = exg("topic list");
  EXPECT_NE(list.out.find("exg/chatter\n"), std::string::npos) << list.out;
  EXPECT_EQ(list.out.find("/request"), std::string::npos) << "service topics are hidden by default";

  auto echo = exg("topic echo exg/listener/heard --count 1");
  EXPECT_EQ(echo.rc, 0) << echo.out;
  EXPECT_NE(echo.out.find("sender: talker\n"), std::string::npos) << echo.out;
  EXPECT_NE(echo.out.find("text: hello\n"), std::string::npos) << echo.out;

  // Clear errors for what does not exist.
  auto missing = exg("lifecycle get nosuch --timeout 0.5");
  EXPECT_EQ(missing.rc, 1);
  EXPECT_EQ(missing.out, "error: no server for service 'exg/nosuch/get_state' (waited 0.5 s)\n");
  auto bad_param = exg("param set talker rate_hz 5000");
  EXPECT_EQ(bad_param.out, "error: parameter 'rate_hz' = 5000 is out of range [0.1, 1000]\n");

  // A DDS process exgrasp did not write shows up in discovery.
  const std::string perf = "ddsperf -i " + std::to_string(exg::dds::Participant::domain_from_env()) + " -D 10 pub >/dev/null 2>&1 &";
  ASSERT_EQ(std::system(perf.c_str()), 0);
  EXPECT_TRUE(eventually([] { return exg("topic list").out.find("DDSPerfRDataKS\n") != std::string::npos; }, 10s));
  // Its rate, though exgrasp does not know its type: hz needs no type.
  auto foreign = exg("topic hz DDSPerfRDataKS --duration 2");
  EXPECT_EQ(foreign.rc, 0) << foreign.out;
  EXPECT_NE(foreign.out.find("average rate: "), std::string::npos) << foreign.out;

  auto hz = exg("topic hz exg/chatter --duration 2.5");
  EXPECT_NE(hz.out.find("average rate: "), std::string::npos) << hz.out;

  // Watch the manager's events from here on.
  exg::dds::Participant pp("demo_test");
  exg::dds::Reader<ManagerEvent> events(pp, "exg/lifecycle_manager/events", exg::dds::QosProfile::command, 0);
  exg::dds::Reader<Heartbeat> heartbeats(pp, "exg/heartbeat", exg::dds::QosProfile::sensor, 32);
  ASSERT_TRUE(eventually([&] { return events.matched() > 0 && heartbeats.matched() > 0; }, 10s));

  // Swap the active talker at runtime; the listener keeps going.
  auto swap = exg("lifecycle swap talker talker_alt");
  ASSERT_EQ(swap.rc, 0) << swap.out;
  EXPECT_EQ(exg("lifecycle get talker").out, "inactive\n");
  EXPECT_EQ(exg("lifecycle get talker_alt").out, "active\n");
  ASSERT_TRUE(eventually([] { return exg("topic echo exg/listener/heard --count 1").out.find("sender: talker_alt\n") != std::string::npos; }, 10s));

  // Anything typed in idl/ can be published from YAML; the listener hears it.
  // It publishes until stopped, and the listener is asked until it has heard it: a
  // publisher that discovers late is late, not missing.
  const exg::testing::Background pub(
      {"topic", "pub", "exg/chatter", "exg::msg::Chatter", "{sender: cli, text: from the shell}", "--times", "0",
       "--rate", "20", "--qos", "sensor"});
  std::string heard;
  EXPECT_TRUE(eventually([&] {
    heard = exg("topic echo exg/listener/heard --count 20").out;
    return heard.find("sender: cli\ntext: from the shell\n") != std::string::npos;
  }, 30s)) << heard;

  // SIGKILL the listener's container; its pid comes from its heartbeat.
  int64_t pid = 0;
  ASSERT_TRUE(eventually([&] {
    for (const auto& hb : heartbeats.take())
      if (hb.component == "listener") pid = hb.pid;
    return pid > 0;
  }, 5s));
  ASSERT_EQ(kill(static_cast<pid_t>(pid), SIGKILL), 0);

  bool lost = false, restored = false;
  ASSERT_TRUE(eventually([&] {
    for (const auto& e : events.take()) {
      if (e.component != "listener") continue;
      lost = lost || e.kind == ManagerEventKind::LOST;
      restored = restored || (lost && e.kind == ManagerEventKind::RESTORED);
    }
    return restored;
  }, 30s)) << "lost=" << lost;
  EXPECT_EQ(exg("lifecycle get listener").out, "active\n");
  int64_t new_pid = 0;
  ASSERT_TRUE(eventually([&] {
    for (const auto& hb : heartbeats.take())
      if (hb.component == "listener") new_pid = hb.pid;
    return new_pid > 0 && new_pid != pid;
  }, 5s));
  // The respawned listener hears the swapped-in talker.
  EXPECT_TRUE(eventually([] { return exg("topic echo exg/listener/heard --count 1").out.find("sender: talker_alt\n") != std::string::npos; }, 10s));

  // Ctrl-C on the launcher shuts everything down cleanly.
  const int status = launch_.stop();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

TEST_F(Demo, ASwapThatCannotHappenLeavesTheOldComponentActive) {
  // Both up: a swap asked for while the manager still brings up the listener waits
  // behind it, and would be refused as "busy" instead of for the missing component.
  for (const char* c : {"talker", "listener"})
    ASSERT_TRUE(eventually([&] { return exg(std::string("lifecycle get ") + c + " --timeout 1").out == "active\n"; }, 30s))
        << c << "\n" << exg("lifecycle list").out;
  // The component to swap in does not exist: the talker is never touched, and the
  // manager's reason comes back within the CLI's own timeout (had the CLI given up
  // first, it would say the service did not answer; no wall-clock bound is asserted,
  // as process start under a sanitizer on a busy machine takes seconds).
  auto ghost = exg("lifecycle swap talker ghost --timeout 3");
  EXPECT_EQ(ghost.rc, 1) << ghost.out;
  EXPECT_NE(ghost.out.find("error: swap refused, 'talker' left active: 'ghost' did not appear within"), std::string::npos)
      << ghost.out;
  EXPECT_EQ(ghost.out.find("did not answer"), std::string::npos) << ghost.out;
  EXPECT_EQ(exg("lifecycle get talker").out, "active\n");
  EXPECT_TRUE(eventually([] { return exg("topic echo exg/listener/heard --count 1").out.find("sender: talker\n") != std::string::npos; }, 10s));
  // The manager did not adopt the ghost: a real swap still works afterwards.
  auto swap = exg("lifecycle swap talker talker_alt");
  EXPECT_EQ(swap.rc, 0) << swap.out;
  EXPECT_EQ(exg("lifecycle get talker_alt").out, "active\n");
  EXPECT_EQ(exg("lifecycle get talker").out, "inactive\n");
}

// The manager restores what the components really were, whoever changed it: a state
// set from the CLI, a swap followed by sets, and parameters set at runtime all come
// back after kill -9 of both containers.
TEST_F(Demo, RespawnRestoresTheRealStateAndRuntimeParameters) {
  ASSERT_TRUE(eventually([] { return exg("lifecycle get listener --timeout 1").out == "active\n"; }, 30s));
  ASSERT_TRUE(eventually([] { return exg("lifecycle get talker --timeout 1").out == "active\n"; }, 10s));
  exg::dds::Participant pp("demo_test");
  exg::dds::Reader<ManagerEvent> events(pp, "exg/lifecycle_manager/events", exg::dds::QosProfile::command, 0);
  exg::dds::Reader<Heartbeat> heartbeats(pp, "exg/heartbeat", exg::dds::QosProfile::sensor, 32);

  ASSERT_EQ(exg("lifecycle swap talker talker_alt").rc, 0);
  ASSERT_EQ(exg("lifecycle set talker_alt deactivate").rc, 0);
  ASSERT_EQ(exg("lifecycle set talker activate").rc, 0);
  ASSERT_EQ(exg("lifecycle set listener deactivate").rc, 0);
  ASSERT_EQ(exg("param set talker text salut").rc, 0);
  ASSERT_EQ(exg("param set listener log_every 7").rc, 0);

  // The pid of the latest heartbeat of each component, once talker and listener sent one.
  const auto heartbeat_pids = [&](std::map<std::string, int64_t>& pids) {
    return eventually([&] {
      for (const auto& hb : heartbeats.take()) pids[hb.component] = hb.pid;
      return pids.count("talker") && pids.count("listener");
    }, 5s);
  };
  std::map<std::string, int64_t> pid;
  ASSERT_TRUE(heartbeat_pids(pid));
  ASSERT_EQ(kill(static_cast<pid_t>(pid["talker"]), SIGKILL), 0);
  ASSERT_EQ(kill(static_cast<pid_t>(pid["listener"]), SIGKILL), 0);

  std::set<std::string> restored;
  ASSERT_TRUE(eventually([&] {
    for (const auto& e : events.take())
      if (e.kind == ManagerEventKind::RESTORED) restored.insert(e.component);
    return restored.count("talker") && restored.count("talker_alt") && restored.count("listener");
  }, 30s)) << ::testing::PrintToString(restored);
  EXPECT_EQ(exg("lifecycle get talker").out, "active\n");
  EXPECT_EQ(exg("lifecycle get talker_alt").out, "inactive\n");
  EXPECT_EQ(exg("lifecycle get listener").out, "inactive\n");
  EXPECT_NE(exg("param get talker text").out.find("text: salut "), std::string::npos);
  EXPECT_NE(exg("param get listener log_every").out.find("log_every: 7 "), std::string::npos);
  // New processes, not the old ones resumed.
  std::map<std::string, int64_t> now;
  ASSERT_TRUE(heartbeat_pids(now));
  EXPECT_NE(now["talker"], pid["talker"]);
  EXPECT_NE(now["listener"], pid["listener"]);
}

TEST_F(Demo, ParametersTakeEffectWhenTheySay) {
  ASSERT_TRUE(eventually([] { return exg("lifecycle get talker --timeout 1").out == "active\n"; }, 30s));
  // Live: the running talker speeds up at once (launched at 20 Hz).
  auto fast = exg("param set talker rate_hz 50");
  ASSERT_EQ(fast.rc, 0) << fast.out;
  EXPECT_NE(fast.out.find("rate_hz: 50  # double, default 10, [0.1, 1000], live"), std::string::npos) << fast.out;
  auto hz = exg("topic hz exg/chatter --duration 3 --window 40");
  const auto at = hz.out.rfind("average rate: ");
  ASSERT_NE(at, std::string::npos) << hz.out;
  // Well above the launched 20 Hz; a loaded machine's talker skips the periods it misses,
  // so not necessarily near 50.
  EXPECT_GT(std::stod(hz.out.substr(at + 14)), 30.0) << hz.out;
  // Read at configure, on an active component: refused, with the reason.
  auto late = exg("param set lifecycle_manager heartbeat_timeout_s 2");
  EXPECT_EQ(late.rc, 1);
  EXPECT_NE(late.out.find("takes effect at configure and 'lifecycle_manager' is active"), std::string::npos) << late.out;
  auto stored = exg("param set lifecycle_manager heartbeat_timeout_s 2 --at-configure");
  EXPECT_EQ(stored.rc, 0) << stored.out;
  EXPECT_NE(stored.out.find("(2 at the next configure)"), std::string::npos) << stored.out;
  auto describe = exg("param describe talker rate_hz");
  EXPECT_NE(describe.out.find("  takes effect: live\n"), std::string::npos) << describe.out;
  // dump -> load round trip: a changed file sets what differs, and only that.
  auto dump = exg("param dump talker");
  EXPECT_NE(dump.out.find("rate_hz: 50\ntext: hello\n"), std::string::npos) << dump.out;
  const std::string file = std::filesystem::temp_directory_path() / ("exg_demo_params_" + std::to_string(getpid()));
  std::ofstream(file) << "rate_hz: 50\ntext: ciao\n";
  auto load = exg("param load talker " + file);
  EXPECT_EQ(load.rc, 0) << load.out;
  EXPECT_EQ(load.out.find("rate_hz"), std::string::npos) << "unchanged, not set again: " << load.out;
  EXPECT_NE(exg("param get talker text").out.find("text: ciao "), std::string::npos);
  std::filesystem::remove(file);
}

TEST_F(Demo, TheCommandsARos2UserReachesFor) {
  ASSERT_TRUE(eventually([] { return exg("lifecycle get listener --timeout 1").out == "active\n"; }, 30s));
  EXPECT_EQ(exg("topic type exg/chatter").out, "exg::msg::Chatter\n");
  // Each command discovers the graph afresh and answers once it has been quiet a
  // moment; on a loaded machine a late participant can miss that, so ask again.
  const auto answers = [](const std::string& command, const std::string& expected) {
    return eventually([&] { return exg(command).out == expected; }, 20s);
  };
  EXPECT_TRUE(answers("topic find exg::msg::Chatter", "exg/chatter\nexg/listener/heard\n"))
      << exg("topic find exg::msg::Chatter").out;
  auto once = exg("topic echo exg/chatter --once");
  EXPECT_EQ(once.rc, 0);
  EXPECT_NE(once.out.find("text: hello\n"), std::string::npos) << once.out;
  auto delay = exg("topic delay exg/chatter --duration 2");
  EXPECT_EQ(delay.rc, 0) << delay.out;
  EXPECT_NE(delay.out.find("average delay: "), std::string::npos) << delay.out;
  auto list = exg("interface list");
  EXPECT_NE(list.out.find("exg::msg::Chatter\n"), std::string::npos);
  auto show = exg("interface show exg::msg::Chatter");
  EXPECT_NE(show.out.find("@final struct Chatter {\n  Header header;"), std::string::npos) << show.out;
  EXPECT_TRUE(answers("node list", "lifecycle_manager\nlistener\ntalker\ntalker_alt\n")) << exg("node list").out;
  auto node = exg("node info talker");
  EXPECT_NE(node.out.find("talker\n  state: active\n"), std::string::npos) << node.out;
  EXPECT_NE(node.out.find("    exg/talker/change_state\n"), std::string::npos) << node.out;
  auto services = exg("service list");
  EXPECT_NE(services.out.find("exg/talker/get_state [exg::msg::GetState]\n"), std::string::npos) << services.out;
  EXPECT_EQ(exg("service type exg/talker/get_state").out, "exg::msg::GetState\n");
  auto called = exg("service call exg/talker/get_parameter '{name: text}'");
  EXPECT_EQ(called.rc, 0) << called.out;
  EXPECT_NE(called.out.find("  value: hello\n"), std::string::npos) << called.out;
  Result doctor{};
  EXPECT_TRUE(eventually([&] { return (doctor = exg("doctor")).out.find("components: 4\n") != std::string::npos; }, 20s))
      << doctor.out;
  EXPECT_EQ(doctor.rc, 0) << doctor.out;
  EXPECT_NE(doctor.out.find("no problems\n"), std::string::npos) << doctor.out;
}

TEST_F(Demo, PublishingAnotherTypeOnATopicIsRefused) {
  ASSERT_TRUE(eventually([] { return exg("lifecycle get talker --timeout 1").out == "active\n"; }, 30s));
  auto wrong = exg("topic pub exg/chatter exg::msg::Heartbeat '{}'");
  EXPECT_EQ(wrong.rc, 1);
  EXPECT_EQ(wrong.out, "error: topic 'exg/chatter' has type exg::msg::Chatter, not exg::msg::Heartbeat "
                       "(see `exg topic info exg/chatter`)\n");
}

// Mistakes caught before anything is on the domain.
TEST(Cli, WrongInputIsAClearError) {
  auto typo = exg("topci list");
  EXPECT_EQ(typo.rc, 1);
  EXPECT_NE(typo.out.find("error: unknown command 'topci' for 'exg' (did you mean 'topic'?); commands: topic,"),
            std::string::npos)
      << typo.out;
  auto sub = exg("lifecycle sett talker activate");
  EXPECT_NE(sub.out.find("error: unknown command 'sett' for 'exg lifecycle' (did you mean 'set'?)"), std::string::npos)
      << sub.out;
  auto bare = exg("lifecycle");
  EXPECT_EQ(bare.out, "error: 'exg lifecycle' needs a command: get, set, list, swap (see exg lifecycle --help)\n");
  auto version = exg("--version");
  EXPECT_EQ(version.out.rfind("exg 0.", 0), 0u) << version.out;
  auto rate = exg("topic pub exg/chatter exg::msg::Chatter '{}' --rate -1");
  EXPECT_NE(rate.rc, 0);
  EXPECT_NE(rate.out.find("--rate: must be 0 or more, got -1"), std::string::npos) << rate.out;
  auto timeout = exg("lifecycle get talker --timeout -2");
  EXPECT_NE(timeout.rc, 0);
  EXPECT_NE(timeout.out.find("--timeout: must be more than 0, got -2"), std::string::npos) << timeout.out;

  // Nothing on the domain: said, not an empty list.
  const std::string empty = "EXG_DOMAIN=230 " + std::string(EXG_BIN_DIR) + "/exg topic list --wait 0.5 2>&1";
  FILE* p = popen(empty.c_str(), "r");
  std::string out;
  char buf[512];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  EXPECT_EQ(WEXITSTATUS(pclose(p)), 1);
  EXPECT_EQ(out.rfind("error: no participants on domain 230", 0), 0u) << out;

  // Launch files checked without starting anything.
  auto good = exg("launch --check " + std::string(EXG_SOURCE_DIR) + "/bringup/talker_demo.yaml");
  EXPECT_EQ(good.rc, 0) << good.out;
  EXPECT_NE(good.out.find("3 processes, 4 components, no problems"), std::string::npos) << good.out;
  auto bad = exg("launch --check " + std::string(EXG_SOURCE_DIR) + "/bringup/talker_demo.yaml rate_hz:=5000");
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.out.find("talker_demo.yaml:16:"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("parameter 'rate_hz' = 5000 is out of range [0.1, 1000]"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("error: " + std::string(EXG_SOURCE_DIR) + "/bringup/talker_demo.yaml: 2 problems"),
            std::string::npos)
      << bad.out;
}

}  // namespace
