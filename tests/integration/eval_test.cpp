// exg eval from the launch file to result lines, resumed without duplicates, run on
// listed seeds, and exg report from them.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <atomic>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "runtime/dds/participant.hpp"
#include "runtime/dds/writer.hpp"
#include "tests/integration/exg_cli.hpp"
#include "tests/support/scratch.hpp"

namespace {

std::pair<int, std::string> exg(const std::string& args) { return exg::testing::run_exg(args); }

// The result lines of a file (its provenance records aside).
std::vector<nlohmann::json> lines(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);)
    if (auto j = nlohmann::json::parse(l); !j.contains("provenance")) out.push_back(j);
  return out;
}

TEST(Eval, ResultLinesAndResume) {
  const std::string out = exg::testing::scratch("eval.jsonl");
  std::filesystem::remove(out);
  const std::string base = " --domain-base " + std::to_string(exg::dds::Participant::domain_from_env() + 50);
  auto [rc, text] = exg("eval --episodes 2 --seed 10 --jobs 2 --out " + out + base);
  ASSERT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("grasp success: 0/2"), std::string::npos) << text;
  auto got = lines(out);
  ASSERT_EQ(got.size(), 2u);
  {  // The first line says what ran.
    std::ifstream in(out);
    std::string first;
    std::getline(in, first);
    const auto p = nlohmann::json::parse(first);
    ASSERT_TRUE(p.contains("provenance")) << first;
    EXPECT_EQ(p["provenance"]["commit"].get<std::string>().size(), 40u) << first;
    EXPECT_TRUE(p["provenance"]["parameters"].contains("executive")) << first;
    EXPECT_TRUE(p["provenance"]["parameters"]["sim"].contains("friction")) << first;
    // The depth sensor model the episodes ran with: the default, noisy one.
    EXPECT_TRUE(p["provenance"]["depth_sensor"].value("noise", false)) << first;
    EXPECT_GT(p["provenance"]["depth_sensor"].value("axial_noise_at_1m_m", 0.0), 0.0) << first;
  }
  for (const auto& j : got) {
    EXPECT_EQ(j["certification"], "ungraspable");
    EXPECT_FALSE(j["success"].get<bool>()) << "the baseline does not grasp flat boxes";
    EXPECT_TRUE(j["stage_seconds"].contains("perceive"));
    EXPECT_EQ(j["box_size"].size(), 3u);
  }
  EXPECT_NE(exg("eval --episodes 3 --seed 10 --out " + out + base).second.find("exists; use --resume"), std::string::npos);
  // A torn line, as a killed run could leave, is skipped and its seed runs again.
  std::ofstream(out, std::ios::app) << "{\"seed\": 12, \"cert";
  std::tie(rc, text) = exg("eval --episodes 3 --seed 10 --resume --out " + out + base);
  ASSERT_EQ(rc, 0) << text;
  // Listed seeds instead of a range (an earlier run's failures, say): only the new one runs.
  std::tie(rc, text) = exg("eval --seeds 12,14 --resume --out " + out + base);
  ASSERT_EQ(rc, 0) << text;
  EXPECT_NE(exg("eval --seeds 1 --seed 3 --out " + out + base).second.find("excludes"), std::string::npos);
  EXPECT_NE(exg("eval --launch-arg checkpoint --out " + out + base).second.find("expected name:=value"),
            std::string::npos);
  // Wrong input is refused before anything starts, and leaves no file behind.
  const std::string never = out + ".never";
  std::tie(rc, text) = exg("eval --reposer nonsense --out " + never + base);
  EXPECT_NE(rc, 0);
  EXPECT_NE(text.find("unknown reposer 'nonsense' (known: guided, learned, mpc, none)"), std::string::npos) << text;
  std::tie(rc, text) = exg("eval --seed -1 --out " + never + base);
  EXPECT_NE(rc, 0);
  EXPECT_NE(text.find("--seed"), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(never));
  std::set<uint64_t> seeds;
  int valid = 0;
  for (const auto& j : lines(out)) {
    ++valid;
    seeds.insert(j["seed"].get<uint64_t>());
  }
  EXPECT_EQ(valid, 4);
  EXPECT_EQ(seeds, (std::set<uint64_t>{10, 11, 12, 14}));

  // The report: one HTML page with the summary, plots and frames inline.
  const std::string dir = out + ".report";
  std::tie(rc, text) = exg("report " + out + " --out " + dir + " --frames 2");
  ASSERT_EQ(rc, 0) << text;
  std::ifstream page(dir + "/index.html");
  const std::string html((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("grasp success</th><td>0/4"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("<h2>Episodes</h2>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>14</td><td>no_grasp</td>"), std::string::npos);
  EXPECT_NE(html.find("<h2>Provenance</h2><table><tr><th>commit</th>"), std::string::npos);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(out);
}

// A seed's line is a function of the seed and the code: re-posing episodes of
// reposer_mpc give the same lines, timing aside, with one job and with two.
TEST(Eval, TheSameSeedGivesTheSameLineWithAnyJobs) {
  const std::string base = " --domain-base " + std::to_string(exg::dds::Participant::domain_from_env() + 70);
  std::string html;  // the one-job run's report
  auto run = [&](int jobs) {
    const std::string out = exg::testing::scratch("repeat_" + std::to_string(jobs));
    std::filesystem::remove(out);
    const auto [rc, text] = exg("eval --seeds 1,3 --reposer mpc --launch-arg reposer_rollouts:=32 --jobs " +
                                std::to_string(jobs) + " --out " + out + base);
    EXPECT_EQ(rc, 0) << text;
    if (jobs == 1) {
      const auto [report_rc, report_text] = exg("report " + out + " --out " + out + ".report --frames 2");
      EXPECT_EQ(report_rc, 0) << report_text;
      std::ifstream page(out + ".report/index.html");
      html.assign(std::istreambuf_iterator<char>(page), std::istreambuf_iterator<char>());
      std::filesystem::remove_all(out + ".report");
    }
    std::map<uint64_t, nlohmann::json> by_seed;
    for (auto j : lines(out)) {
      for (const char* k : {"stage_seconds", "job"}) j.erase(k);
      for (auto& a : j["actions"]) a.erase("decision_s");
      by_seed[j["seed"].get<uint64_t>()] = j;
    }
    std::filesystem::remove(out);
    return by_seed;
  };
  const auto one = run(1), two = run(2);
  ASSERT_EQ(one.size(), 2u);
  int steps = 0;
  std::size_t moments = 0;
  for (const auto& [seed, j] : one) {
    ASSERT_TRUE(two.count(seed));
    EXPECT_EQ(j, two.at(seed)) << "seed " << seed;  // the moments' sim times too
    steps += static_cast<int>(j["actions"].size());
    // A moment at the end of every push carried out, and at the lift of a grasp.
    int pushes = 0, marked = 0;
    for (const auto& a : j["actions"]) pushes += a["outcome"] == "executed" || a["outcome"] == "blocked";
    for (const auto& m : j["moments"]) {
      marked += m["label"].get<std::string>().rfind("push, step ", 0) == 0;
      EXPECT_EQ(m["arm"].size(), 7u);
      EXPECT_EQ(m["box_pose"].size(), 7u);
    }
    EXPECT_EQ(marked, pushes) << j.dump();
    if (j["executive_grasped"].get<bool>()) {
      EXPECT_EQ(j["moments"].back()["label"].get<std::string>().rfind("lift", 0), 0u) << j.dump();
    }
    moments += j["moments"].size();
  }
  EXPECT_GT(steps, 0) << "the episodes should re-pose, or the check says little";
  // The report shows each episode as a strip: its start, then a picture per moment.
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto at = html.find(what); at != std::string::npos; at = html.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<div class='strip'>"), 2u);
  EXPECT_EQ(count("<figure><img"), 2 + moments);
  EXPECT_NE(html.find("<figcaption>push, step 1"), std::string::npos);
}

// A domain another system of this host is using is refused, with the components heard,
// and the refused run leaves no results file that the next would be refused for.
TEST(Eval, RefusesABusyDomainAndLeavesNoEmptyResultsFile) {
  exg::dds::Participant pp("eval_test");
  exg::dds::Writer<exg::msg::Heartbeat> heartbeats(pp, "exg/heartbeat", exg::dds::QosProfile::sensor);
  std::atomic<bool> stop{false};
  // An executive's beats: a component the eval's own launch starts, so they count
  // wherever they come from.
  std::thread beating([&] {
    exg::msg::Heartbeat hb;
    hb.component = "executive";
    hb.pid = getpid();
    while (!stop) {
      heartbeats.write(hb);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));  // a heartbeat's period, not a wait
    }
  });
  const std::string out = exg::testing::scratch("busy.jsonl");
  std::filesystem::remove(out);
  const auto [rc, text] = exg("eval --episodes 1 --reposer none --out " + out + " --domain-base " + std::to_string(exg::dds::Participant::domain_from_env()));
  stop = true;
  beating.join();
  EXPECT_NE(rc, 0) << text;
  EXPECT_NE(text.find("is in use by another system (heartbeats from executive)"), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(out)) << "a refused run left " << out;
}

}  // namespace
