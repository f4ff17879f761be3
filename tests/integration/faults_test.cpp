// Faults in the middle of `exg eval` on the demo system (a process per component,
// under the lifecycle manager): every process SIGKILLed in turn, exg eval itself
// SIGKILLed and resumed, a component stalled (SIGSTOP). The kills use reposer_mpc
// (quick decisions), so that every component is at work in every episode; the
// others the baseline reposer: quick, and deterministic, so a resumed episode must
// come out as it would have without the fault.
#include <gtest/gtest.h>

#include <filesystem>
#include <algorithm>
#include <deque>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "exg/msg/types.hpp"
#include "runtime/dds/participant.hpp"
#include "runtime/dds/reader.hpp"
#include "tests/integration/exg_cli.hpp"
#include "tests/support/scratch.hpp"
#include "tools/exg/results.hpp"

namespace {

using namespace std::chrono_literals;
using exg::testing::Background;
using exg::testing::eventually;
using exg::testing::find_descendant;
using exg::testing::scratch;
using json = nlohmann::json;

std::vector<json> lines(const std::string& path) {
  std::vector<json> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) {
    const json j = json::parse(l, nullptr, false);
    if (!j.is_discarded() && !j.contains("provenance")) out.push_back(j);  // results, not what ran
  }
  return out;
}

std::string domain_base() { return std::to_string(exg::dds::Participant::domain_from_env() + 60); }

// Background `exg eval` of `episodes` episodes into a fresh results file.
struct EvalRun {
  EvalRun(const std::string& name, int episodes, const std::string& launch = "", bool resume = false,
          const std::string& reposer = "none")
      : out(scratch(name + ".jsonl")), log(scratch(name + ".log")) {
    if (!resume) std::filesystem::remove(out);
    std::vector<std::string> args{"eval", "--episodes", std::to_string(episodes), "--seed", "0", "--reposer", reposer,
                                  "--out", out, "--domain-base", domain_base()};
    if (!launch.empty()) args.insert(args.end(), {"--launch", launch});
    if (resume) args.push_back("--resume");
    proc = std::make_unique<Background>(args, log);
  }
  std::size_t count() const { return lines(out).size(); }
  // What exg eval printed, then the end of what the system it ran printed.
  std::string output() const {
    std::ifstream in(log);
    std::string text{(std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()};
    std::deque<std::string> tail;
    std::ifstream system(out + ".job0.log");
    for (std::string l; std::getline(system, l);) {
      tail.push_back(l);
      if (tail.size() > 80) tail.pop_front();
    }
    text += "\n--- the last " + std::to_string(tail.size()) + " lines of " + out + ".job0.log:\n";
    for (const auto& l : tail) text += l + "\n";
    return text;
  }
  // The process of the system's container `name`, or 0.
  pid_t container(const std::string& name) const { return find_descendant(proc->pid(), "--name " + name + " "); }

  // Waits until the sim has reset for an episode that has no line yet: the next
  // one is under way (the evaluator's topic, read here as exg eval reads it).
  bool next_episode_begun(std::chrono::milliseconds limit) {
    std::set<uint64_t> recorded;
    for (const auto& j : lines(out)) recorded.insert(j["seed"].get<uint64_t>());
    return exg::testing::first_sample(
               truth, [&](const exg::msg::GroundTruth& g) { return g.sample_index == 0 && !recorded.count(g.seed); },
               limit)
        .has_value();
  }

  std::string out, log;
  std::unique_ptr<Background> proc;
  exg::dds::Participant pp{"faults_test", std::stoi(domain_base())};  // the job's domain
  exg::dds::Reader<exg::msg::GroundTruth> truth{pp, "exg/sim/ground_truth", exg::dds::QosProfile::state, 256};
};

std::string fmt_seconds(const std::vector<double>& s) {
  std::string out;
  char buf[32];
  for (double x : s) {
    std::snprintf(buf, sizeof buf, "%s%.1f s", out.empty() ? "" : ", ", x);
    out += buf;
  }
  return out.empty() ? "none" : out;
}

// Every line once, seeds 0..n-1 in some order.
void expect_each_seed_once(const std::vector<json>& got, int n) {
  std::multiset<uint64_t> seeds;
  for (const auto& j : got) seeds.insert(j["seed"].get<uint64_t>());
  std::multiset<uint64_t> want;
  for (int s = 0; s < n; ++s) want.insert(s);
  EXPECT_EQ(seeds, want);
}

TEST(Faults, EveryProcessKilledMidEpisodeIsRestoredAndTheEpisodeRetried) {
  constexpr int kEpisodes = 20;
  EvalRun eval("kill", kEpisodes, EXG_SOURCE_DIR "/tests/integration/faults.yaml", false, "mpc");
  ASSERT_TRUE(eval.proc->started());
  // The manager second to last: the executive's loss after it is noticed and
  // restored by the respawned manager.
  const std::vector<std::pair<std::string, std::string>> victims{
      {"sim_container", "sim"},           {"perception_container", "perception"},
      {"grasping_container", "grasping"}, {"pose_reasoner_container", "pose_reasoner"},
      {"motion_container", "motion"},     {"reposer_mpc_container", "reposer_mpc"},
      {"manager_container", ""},          {"executive_container", "executive"}};
  // An episode of ten re-posing steps takes about a minute under ASan; a retried one
  // that long again, after its restore.
  constexpr auto kEpisodeLimit = 180s;
  for (const auto& [container, component] : victims) {
    // Mid-episode: once a line has landed, as the next episode begins.
    const std::size_t before = eval.count();
    ASSERT_TRUE(eventually([&] { return eval.count() > before; }, kEpisodeLimit)) << eval.output();
    ASSERT_TRUE(eval.next_episode_begun(30s)) << eval.output();
    const pid_t pid = eval.container(container);
    ASSERT_GT(pid, 0) << container;
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    if (component.empty()) {  // the manager: respawned, and the run goes on
      ASSERT_TRUE(eventually([&] { return eval.container(container) > 0 && eval.container(container) != pid; }, 10s));
      continue;
    }
    // The lost component's episode is recorded as interrupted and retried.
    EXPECT_TRUE(eventually([&] {
      for (const auto& j : lines(eval.out))
        for (const auto& i : j["interruptions"])
          if (i["detail"].get<std::string>().find(component + " (") != std::string::npos) return true;
      return false;
    }, kEpisodeLimit)) << container << " killed; no line records its loss\n" << eval.output();
  }
  ASSERT_EQ(eval.proc->wait(), 0) << eval.output();
  const auto got = lines(eval.out);
  expect_each_seed_once(got, kEpisodes);
  for (const auto& j : got) {  // whatever the episode's outcome, not one of the faults'
    const std::string why = j["failure_reason"];
    EXPECT_TRUE(why != "component_lost" && why.find("_timeout") == std::string::npos &&
                why.find("_unavailable") == std::string::npos && why != "executive_failed")
        << "seed " << j["seed"] << ": " << why << " " << j["failure_detail"];
    for (const auto& i : j["interruptions"]) {
      EXPECT_EQ(i["reason"], "component_lost") << j.dump();
      EXPECT_NE(i["stage"].get<std::string>(), "") << j.dump();
    }
  }
}

// The manager and then the executive, back to back, 20 times: the run that once
// waited its full 600 s because the respawned manager's LOST event went unheard.
// Even rounds kill the executive while no manager runs, odd ones the moment a new
// manager has started. After each, an episode must be recorded within the
// executive's heartbeat timeout (3 s in exg eval) plus the restore.
TEST(Faults, TheManagerAndThenTheExecutiveKilledTwentyTimesLoseNoEpisode) {
  constexpr int kRounds = 20;
  constexpr auto kRecorded = 30s;  // 3 s of silence, two respawns, a configure, one episode
  // More episodes than the rounds can use (one takes under a second): stopped below.
  EvalRun eval("twice", 1000, EXG_SOURCE_DIR "/tests/integration/kill_loop.yaml");
  ASSERT_TRUE(eventually([&] { return eval.count() >= 1; }, 60s)) << eval.output();
  std::vector<double> seconds;  // kill to recorded episode, round by round
  for (int round = 0; round < kRounds; ++round) {
    const pid_t manager = eval.container("manager_container");
    ASSERT_GT(manager, 0) << "round " << round << "\n" << eval.output();
    ASSERT_EQ(kill(manager, SIGKILL), 0);
    if (round % 2 == 1) {
      ASSERT_TRUE(eventually([&] { return eval.container("manager_container") > 0 && eval.container("manager_container") != manager; },
                             10s)) << "round " << round << ": the manager was not respawned\n" << eval.output();
    }
    const pid_t executive = eval.container("executive_container");
    ASSERT_GT(executive, 0) << "round " << round;
    ASSERT_EQ(kill(executive, SIGKILL), 0);
    const auto killed = std::chrono::steady_clock::now();
    const std::size_t before = eval.count();  // from here on, only a restored executive adds one
    ASSERT_TRUE(eventually([&] { return eval.count() > before; }, kRecorded))
        << "round " << round << ": no episode recorded " << kRecorded.count() << " s after the kills (rounds before: "
        << fmt_seconds(seconds) << ")\n" << eval.output();
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count());
  }
  std::sort(seconds.begin(), seconds.end());
  std::cout << "kill to recorded episode over " << kRounds << " rounds: median " << seconds[kRounds / 2] << " s, slowest "
            << seconds.back() << " s\n";
  ASSERT_EQ(eval.proc->stop(), 0) << eval.output();  // as Ctrl-C: the episode in flight is finished first
  const auto got = lines(eval.out);
  expect_each_seed_once(got, static_cast<int>(got.size()));
  int interrupted = 0;
  for (const auto& j : got) {  // retried, never failed by a kill
    EXPECT_NE(j["failure_reason"], "component_lost") << j.dump();
    for (const auto& i : j["interruptions"])
      interrupted += i["detail"].get<std::string>().find("executive") != std::string::npos;
  }
  // A kill between two episodes interrupts none; most land in one.
  EXPECT_GE(interrupted, kRounds / 2) << eval.output();
}

TEST(Faults, ResumedAfterSigkillGivesTheUninterruptedResults) {
  constexpr int kEpisodes = 8;
  EvalRun whole("whole", kEpisodes);
  ASSERT_EQ(whole.proc->wait(), 0) << whole.output();

  {
    EvalRun cut("cut", kEpisodes);
    ASSERT_TRUE(eventually([&] { return cut.count() >= 3; }, 60s)) << cut.output();
    ASSERT_TRUE(cut.next_episode_begun(30s)) << cut.output();  // mid-episode
    cut.proc->signal_and_wait(SIGKILL);
  }
  EXPECT_LT(lines(scratch("cut.jsonl")).size(), std::size_t{kEpisodes});
  // Its system dies with it; the resumed run waits for the domain to be quiet.
  EvalRun resumed("cut", kEpisodes, "", /*resume=*/true);
  ASSERT_EQ(resumed.proc->wait(), 0) << resumed.output();
  const auto a = lines(whole.out), b = lines(resumed.out);
  expect_each_seed_once(b, kEpisodes);
  std::map<uint64_t, json> by_seed;
  for (const auto& j : a) by_seed[j["seed"]] = exg::results::without_timing(j);
  for (const auto& j : b) EXPECT_EQ(exg::results::without_timing(j), by_seed[j["seed"]]) << "seed " << j["seed"];
}

TEST(Faults, AStalledComponentIsKilledByTheWatchdogAndItsEpisodeRetried) {
  constexpr int kEpisodes = 4;
  EvalRun eval("watchdog", kEpisodes, EXG_SOURCE_DIR "/tests/integration/watchdog.yaml");
  ASSERT_TRUE(eventually([&] { return eval.count() >= 1; }, 60s)) << eval.output();
  const pid_t stalled = eval.container("perception_container");
  ASSERT_GT(stalled, 0);
  ASSERT_EQ(kill(stalled, SIGSTOP), 0);
  // Never resumed: the watchdog kills it and the launcher starts another.
  EXPECT_TRUE(eventually([&] {
    const pid_t now = eval.container("perception_container");
    return now > 0 && now != stalled;
  }, 30s)) << eval.output();
  ASSERT_EQ(eval.proc->wait(), 0) << eval.output();
  const auto got = lines(eval.out);
  expect_each_seed_once(got, kEpisodes);
  bool recorded = false;
  for (const auto& j : got) {  // as after a crash: the episode retried, none failed by the stall
    const std::string why = j["failure_reason"];
    EXPECT_TRUE(why != "component_lost" && why.find("_timeout") == std::string::npos &&
                why.find("_unavailable") == std::string::npos)
        << "seed " << j["seed"] << ": " << why << " " << j["failure_detail"];
    for (const auto& i : j["interruptions"])
      recorded = recorded || i["detail"].get<std::string>().find("perception (") != std::string::npos;
  }
  EXPECT_TRUE(recorded) << "no line records perception's loss\n" << eval.output();
}

TEST(Faults, StalledComponentFailsEpisodesByNameAndNothingHangs) {
  // The executive waits 2 s for any answer; the manager takes 60 s to call anyone lost.
  constexpr int kEpisodes = 10;
  EvalRun eval("stall", kEpisodes, EXG_SOURCE_DIR "/tests/integration/stall.yaml");
  ASSERT_TRUE(eventually([&] { return eval.count() >= 2; }, 60s)) << eval.output();
  const pid_t perception = eval.container("perception_container");
  ASSERT_GT(perception, 0);
  ASSERT_EQ(kill(perception, SIGSTOP), 0);
  const std::size_t stalled_from = eval.count();
  // Episodes go on failing, each within its timeout, while perception is stopped.
  EXPECT_TRUE(eventually([&] { return eval.count() >= stalled_from + 2; }, 30s)) << eval.output();
  kill(perception, SIGCONT);
  ASSERT_EQ(eval.proc->wait(), 0) << eval.output();
  const auto got = lines(eval.out);
  expect_each_seed_once(got, kEpisodes);
  // Each fails at perception, by name: the call times out, or, once the stopped
  // process's DDS lease has run out (3 s), no server is there to call.
  int stalled = 0;
  for (const auto& j : got) {
    const std::string why = j["failure_reason"];
    stalled += why == "perceive_timeout" || why == "perceive_unavailable";
  }
  EXPECT_GE(stalled, 2);
  // Once it runs again, so do the episodes.
  const std::string last = got.back()["failure_reason"];
  EXPECT_TRUE(last == "no_grasp" || last == "not_certified") << got.back().dump();
}

}  // namespace
