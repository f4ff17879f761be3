// The system on two hosts: two network namespaces joined by a veth pair, made here as
// root, with addresses only on that pair. The robot cell's share (sim, executive,
// lifecycle manager) runs in one, under exg eval; the seeing and planning share
// (perception, grasping, pose reasoner, motion, reposer) in the other, started by hand
// as a second computer would start it. Episodes come out as on one host; then faults
// on the link for whole episodes (10% loss, a slow link) and a 3 s partition in the
// middle of one: every episode finishes or ends with a named reason, a seed's line
// once. Skipped, saying why, where namespaces cannot be made (not root).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "runtime/dds/participant.hpp"
#include "tests/integration/exg_cli.hpp"
#include "tests/support/scratch.hpp"
#include "tools/exg/results.hpp"

namespace {

using namespace std::chrono_literals;
using exg::testing::Background;
using exg::testing::eventually;
using exg::testing::scratch;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;


std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<json> results(const std::string& path) {
  std::vector<json> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) {
    const json j = json::parse(l, nullptr, false);
    if (!j.is_discarded() && !j.contains("provenance")) out.push_back(j);
  }
  return out;
}

// `command` in a shell; its exit status.
int sh(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

// Two hosts, `cell` and `compute`, on one kernel.
class TwoHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "making network namespaces needs root (CI runs as root)";
    const int tag = getpid() % 100000;
    for (auto* h : {&cell_, &compute_}) h->ns = "exg" + std::to_string(tag) + (h == &cell_ ? "c" : "p");
    cell_.veth = cell_.ns + "v", compute_.veth = compute_.ns + "v";
    const std::string net = "10.213." + std::to_string(tag % 250) + ".";
    cell_.address = net + "1", compute_.address = net + "2";
    const char* cannot = "ip netns add failed: this kernel or container cannot make network namespaces";
    if (sh("ip netns add " + cell_.ns) != 0) GTEST_SKIP() << cannot;
    made_ = true;  // TearDown deletes both namespaces (one that is not there, harmlessly)
    if (sh("ip netns add " + compute_.ns) != 0) GTEST_SKIP() << cannot;
    ASSERT_EQ(sh("ip link add " + cell_.veth + " netns " + cell_.ns + " type veth peer name " + compute_.veth +
                 " netns " + compute_.ns), 0);
    for (const Host* h : {&cell_, &compute_}) {
      ASSERT_EQ(sh("ip -n " + h->ns + " addr add " + h->address + "/24 dev " + h->veth), 0);
      ASSERT_EQ(sh("ip -n " + h->ns + " link set " + h->veth + " up"), 0);
      ASSERT_EQ(sh("ip -n " + h->ns + " link set lo up"), 0);
    }
    domain_ = std::to_string(exg::dds::Participant::domain_from_env() + 60);
  }
  void TearDown() override {
    share_.reset();
    if (!keystore_.empty()) std::filesystem::remove_all(keystore_);
    if (made_) sh("ip netns del " + cell_.ns + "; ip netns del " + compute_.ns);  // the veth pair goes with them
  }

  struct Host {
    std::string name, ns, veth, address;
  };

  // `exg ARGS` on `h`, as a process there would run it: its own host name, the
  // network configuration with both hosts as peers.
  std::vector<std::string> on(const Host& h, std::vector<std::string> args) const {
    std::vector<std::string> argv{"ip", "netns", "exec", h.ns, "env", "-u", "CYCLONEDDS_URI", "EXG_HOST=" + h.name,
                                  "EXG_PEERS=" + cell_.address + "," + compute_.address, "EXG_INTERFACE=" + h.veth,
                                  "EXG_DOMAIN=" + domain_, "EXG_SECURITY=" + keystore_,
                                  std::string(EXG_BIN_DIR) + "/exg"};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
  std::unique_ptr<Background> spawn(const Host& h, std::vector<std::string> args, const std::string& log) const {
    return std::make_unique<Background>("/usr/bin/env", on(h, std::move(args)), log);
  }

  // The compute host's share of bringup/demo.yaml, left running across evals.
  void start_compute_share() {
    share_log_ = scratch("compute_share.log");
    share_ = spawn(compute_, {"launch", EXG_SOURCE_DIR "/bringup/demo.yaml", "cell_host:=false"}, share_log_);
    ASSERT_TRUE(share_->started());
  }

  // exg eval on the cell host, starting its share of the system there.
  struct Eval {
    std::string out, log;
    std::unique_ptr<Background> proc;
    std::string system_log() const { return out + ".job0.log"; }
    std::string output() const {
      std::deque<std::string> tail;
      std::ifstream system(system_log());
      for (std::string l; std::getline(system, l);) {
        tail.push_back(l);
        if (tail.size() > 80) tail.pop_front();
      }
      std::string text = slurp(log) + "\n--- the last lines of " + system_log() + ":\n";
      for (const auto& l : tail) text += l + "\n";
      return text;
    }
  };
  Eval eval_on_cell(const std::string& name, int episodes, const std::string& reposer = "none") {
    Eval e{scratch(name + ".jsonl"), scratch(name + ".log"), nullptr};
    std::filesystem::remove(e.out);
    e.proc = spawn(cell_, {"eval", "--episodes", std::to_string(episodes), "--seed", "0", "--reposer", reposer,
                           "--launch-arg", "compute_host:=false", "--domain-base", domain_, "--out", e.out},
                   e.log);
    return e;
  }
  // Waits for `e` to end by itself: its exit code, or -1 past `limit` (it is stopped).
  static int finish(Eval& e, std::chrono::seconds limit) {
    int status = 0;
    if (!e.proc->wait_for(limit, status)) return e.proc->stop(), -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // `command` in each host's namespace (the link's two ends), with VETH its end.
  void on_both_ends(const std::string& command) {
    for (const Host* h : {&cell_, &compute_}) {
      std::string c = command;
      for (auto at = c.find("VETH"); at != std::string::npos; at = c.find("VETH")) c.replace(at, 4, h->veth);
      ASSERT_EQ(sh("ip netns exec " + h->ns + " " + c), 0) << c;
    }
  }

  Host cell_{"cell"}, compute_{"compute"};
  std::string domain_, share_log_;
  std::string keystore_;  // EXG_SECURITY on both hosts (empty: off)
  std::unique_ptr<Background> share_;
  bool made_ = false;
};

void expect_each_seed_once(const std::vector<json>& got, int n) {
  std::multiset<uint64_t> seeds, want;
  for (const auto& j : got) seeds.insert(j["seed"].get<uint64_t>());
  for (int s = 0; s < n; ++s) want.insert(s);
  EXPECT_EQ(seeds, want);
}

// Whatever a fault did to an episode, its line says how it ended.
void expect_each_named_or_finished(const std::vector<json>& got, const std::string& fault) {
  for (const auto& j : got)
    EXPECT_TRUE(j["success"].get<bool>() || !j.value("failure_reason", "").empty() ||
                j.value("certification", "") == "graspable")
        << fault << ": seed " << j["seed"] << " ended unsuccessful without a reason: " << j.dump();
}

TEST_F(TwoHosts, EpisodesComeOutAsOnOneHost) {
  constexpr int kEpisodes = 3;
  ASSERT_NO_FATAL_FAILURE(start_compute_share());
  // reposer_mpc: every kind of call crosses the link (clouds, pose reasoning, pushes
  // planned and executed, the grasp).
  Eval split = eval_on_cell("split", kEpisodes, "mpc");
  ASSERT_EQ(finish(split, 300s), 0) << split.output();
  // Nothing of the compute share ran on the cell host: its system log started none of it.
  const std::string cell_log = slurp(split.system_log());
  EXPECT_EQ(cell_log.find("started perception_container"), std::string::npos) << cell_log;
  EXPECT_NE(slurp(share_log_).find("started perception_container"), std::string::npos) << slurp(share_log_);

  // The same seeds on one host (the test's own namespace, loopback).
  const std::string one_out = scratch("one.jsonl");
  std::filesystem::remove(one_out);
  auto [rc, text] = exg::testing::run_exg("eval --episodes " + std::to_string(kEpisodes) +
                                          " --seed 0 --reposer mpc --domain-base " +
                                          std::to_string(std::stoi(domain_) + 1) + " --out " + one_out);
  ASSERT_EQ(rc, 0) << text;
  const auto a = results(split.out), b = results(one_out);
  expect_each_seed_once(a, kEpisodes);
  std::map<uint64_t, json> one_host;
  for (const auto& j : b) one_host[j["seed"]] = exg::results::without_timing(j);
  for (const auto& j : a) EXPECT_EQ(exg::results::without_timing(j), one_host[j["seed"]]) << "seed " << j["seed"];

  // Sharded: each host runs its own whole system (its own domain) on its share of the
  // seeds, both at once; exg report merges the two files into the one-host summary.
  share_.reset();
  std::vector<Eval> shards;
  for (int k = 1; k <= 2; ++k) {
    const Host& h = k == 1 ? cell_ : compute_;
    Eval e{scratch("shard" + std::to_string(k) + ".jsonl"), scratch("shard" + std::to_string(k) + ".log"), nullptr};
    std::filesystem::remove(e.out);
    e.proc = spawn(h, {"eval", "--episodes", std::to_string(kEpisodes), "--seed", "0", "--reposer", "mpc", "--shard",
                       std::to_string(k) + "/2", "--domain-base", std::to_string(std::stoi(domain_) + 1 + k), "--out",
                       e.out}, e.log);
    shards.push_back(std::move(e));
  }
  for (auto& e : shards) ASSERT_EQ(finish(e, 300s), 0) << e.output();
  EXPECT_EQ(results(shards[0].out).size(), 2u);  // seeds 0 and 2
  EXPECT_EQ(results(shards[1].out).size(), 1u);  // seed 1
  const auto summary_of = [&](const std::string& files, const std::string& dir) {
    auto [code, said] = exg::testing::run_exg("report " + files + " --frames 0 --out " + dir);
    EXPECT_EQ(code, 0) << said;
    const std::string html = slurp(dir + "/index.html");
    // The counts, the rate and the outcomes (not the stage times that follow).
    const auto from = html.find("<h2>Summary</h2>"), to = html.find("<h3>Mean time", from);
    return from == std::string::npos ? html : html.substr(from, to - from);
  };
  EXPECT_EQ(summary_of(shards[0].out + " " + shards[1].out, scratch("merged")), summary_of(one_out, scratch("whole")));
}

// DDS Security across the hosts: one keystore (its public/ and enclaves/ copied to
// both, as a cell would; here they share the file system), every component its
// container's enclave, an episode with every kind of call crossing the link.
TEST_F(TwoHosts, ASecuredSystemRunsAnEpisodeAcrossTheHosts) {
  keystore_ = scratch("keys");
  std::filesystem::remove_all(keystore_);
  for (const std::string& args : {"security create-keystore " + keystore_,
                                  "security create-enclave " + keystore_ + " cli --all-topics",
                                  "security create-enclave " + keystore_ + " --launch " EXG_SOURCE_DIR "/bringup/demo.yaml"}) {
    auto [rc, text] = exg::testing::run_exg(args);
    ASSERT_EQ(rc, 0) << args << "\n" << text;
  }
  ASSERT_NO_FATAL_FAILURE(start_compute_share());
  Eval secured = eval_on_cell("secured", 1, "mpc");
  ASSERT_EQ(finish(secured, 300s), 0) << secured.output() << "\n--- compute share:\n" << slurp(share_log_);
  const auto got = results(secured.out);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(got[0]["success"].get<bool>()) << got[0].dump();  // as seed 0 is unsecured (the test above)
  EXPECT_NE(slurp(share_log_).find("started perception_container"), std::string::npos) << slurp(share_log_);
}

// Faults on the link: 10% of packets dropped each way and a slow link (both for
// whole runs), then the link down for 3 s in the middle of an episode; reposer_mpc
// episodes, pushes and all.
TEST_F(TwoHosts, EveryEpisodeOnAFaultyLinkFinishesOrSaysWhyAndHasOneLine) {
  constexpr int kEpisodes = 2;
  ASSERT_NO_FATAL_FAILURE(start_compute_share());
  struct Fault {
    std::string name, on, off;
  };
  const std::vector<Fault> whole_run{
      {"loss", "sh -c 'nft add table inet exg_loss && nft add chain inet exg_loss out \"{ type filter hook output "
               "priority 0; }\" && nft add rule inet exg_loss out oifname VETH numgen random mod 100 \\< 10 drop'",
       "nft delete table inet exg_loss"},
      {"slow", "tc qdisc add dev VETH root tbf rate 20mbit burst 64kb latency 200ms", "tc qdisc del dev VETH root"}};
  for (const auto& f : whole_run) {
    ASSERT_NO_FATAL_FAILURE(on_both_ends(f.on));
    Eval e = eval_on_cell(f.name, kEpisodes, "mpc");
    const int rc = finish(e, 400s);
    ASSERT_NO_FATAL_FAILURE(on_both_ends(f.off));
    ASSERT_EQ(rc, 0) << f.name << "\n" << e.output();
    const auto got = results(e.out);
    expect_each_seed_once(got, kEpisodes);
    expect_each_named_or_finished(got, f.name);
    std::cout << f.name << ": ";
    for (const auto& j : got)
      std::cout << "seed " << j["seed"] << " " << (j["success"].get<bool>() ? "success" : j.value("failure_reason", "?"))
                << " (" << j["interruptions"].size() << " interruptions)  ";
    std::cout << "\n";
  }

  // The partition: the link down for 3 s or more as the second episode begins.
  Eval e = eval_on_cell("partition", kEpisodes, "mpc");
  ASSERT_TRUE(eventually([&] { return slurp(e.system_log()).find("[sim] episode 1:") != std::string::npos; }, 300s))
      << e.output();
  ASSERT_EQ(sh("ip -n " + cell_.ns + " link set " + cell_.veth + " down"), 0);
  const auto down = Clock::now();
  // The link stays down until the manager reports the host silent (after its 2 s
  // heartbeat timeout; once the link is up again it never could), and at least 3 s.
  double reported_s = -1;
  eventually([&] {
    if (slurp(e.system_log()).find("host 'compute' went silent") == std::string::npos) return false;
    reported_s = std::chrono::duration<double>(Clock::now() - down).count();
    return true;
  }, 20s);
  std::this_thread::sleep_until(down + 3s);  // the partition's least length, not a wait for a condition
  ASSERT_EQ(sh("ip -n " + cell_.ns + " link set " + cell_.veth + " up"), 0);
  ASSERT_EQ(finish(e, 400s), 0) << e.output();
  EXPECT_GT(reported_s, 0) << "the manager did not report the compute host silent within 20 s of the partition\n"
                           << e.output();
  std::cout << "partition: the manager reported the compute host silent " << reported_s << " s after the link went down\n";
  EXPECT_TRUE(eventually([&] { return slurp(e.system_log()).find("host 'compute' is heard from again") != std::string::npos; },
                         30s)) << e.output();
  const auto got = results(e.out);
  expect_each_seed_once(got, kEpisodes);
  expect_each_named_or_finished(got, "partition");
}

}  // namespace
