// exg eval: seeded episodes, J at a time, each job with its own system (bringup/
// eval.yaml) in its own DDS domain; one JSON line per episode, appended and flushed
// whole (a crash or Ctrl-C never leaves half a line); --resume skips seeds already in
// the file; a progress bar with ETA and the running success rate; a summary with a
// 95% Wilson interval and counts by outcome (tools/exg/results.hpp holds the rules).
// The evaluator is the one reader of exg/sim/ground_truth: it judges success from
// every ground-truth sample of the hold, not from the executive's word. The first
// line a run writes is its provenance: commit, command, launch file and the
// parameters of every component.
//
// Faults: a job's system dies with it (even with exg eval SIGKILLed), and a job
// does not start on a domain where another system still runs. The executive retries
// an episode a lost component interrupted; exg eval does the same when the lost one
// is the executive itself. Either way the seed has one line, which lists the
// interruptions.
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <condition_variable>
#include <cstring>
#include <ctime>
#include <fcntl.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <tuple>

#include <nlohmann/json.hpp>

#include "components/lifecycle_manager/heartbeat_watch.hpp"
#include "components/lifecycle_manager/loss_watch.hpp"
#include "components/sim/depth_sensor.hpp"
#include "runtime/bag/recorder.hpp"
#include "runtime/component/component.hpp"
#include "runtime/container/container.hpp"
#include "runtime/dds/executor.hpp"
#include "runtime/dds/service.hpp"
#include "runtime/launch/launch_file.hpp"
#include "tools/exg/cli_common.hpp"
#include "tools/exg/process_memory.hpp"
#include "tools/exg/results.hpp"

extern char** environ;

namespace exg::cli {
namespace {

// The executive is lost to exg eval after this long without its heartbeat (sent
// every 100 ms from its own thread, so silence is a dead or stopped process).
constexpr std::chrono::milliseconds kExecutiveSilence{3000};

// Starts `argv` with `env` in its own process group (a Ctrl-C at the terminal reaches
// exg eval only, which finishes the episode in flight, writes its line and then stops
// the system), output to `log`. The child gets SIGTERM if the thread that started it
// ends, so a SIGKILLed exg eval leaves no system behind.
pid_t start_system(std::vector<std::string> args, std::vector<std::string> env, const std::string& log) {
  std::vector<char*> argv, envp;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw CliError("cannot start " + args[0] + ": " + std::strerror(errno));
  if (pid == 0) {  // only async-signal-safe calls until exec
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  return pid;
}

}  // namespace
}  // namespace exg::cli

namespace exg::cli {

namespace {

using namespace std::chrono;
using json = nlohmann::json;

struct EvalOptions {
  int episodes = 10;
  uint64_t seed = 0;
  std::vector<uint64_t> seeds;  // instead of --episodes/--seed, e.g. an earlier run's failures
  std::string shard;            // "K/N": this run's share of the seeds (empty: all)
  std::string reposer = "none";
  int jobs = 1;
  std::string out = "out/eval.jsonl";
  bool resume = false;
  int domain_base = 120;
  std::string launch = EXG_SOURCE_DIR "/bringup/demo.yaml";  // lifecycle-managed, a process per component
  std::vector<std::string> launch_args;                      // name:=value, as exg launch takes them
  std::string memory;  // JSON lines: every process's RSS after each episode
  std::string record_dir;  // one MCAP recording per episode here, when set
  std::string command;  // as typed, for the provenance
};

// The reposers a launch file of bringup/ serves, and the file.
const std::map<std::string, std::string>& known_reposers() {
  static const std::map<std::string, std::string> k{{"none", EXG_SOURCE_DIR "/bringup/demo.yaml"},
                                                    {"mpc", EXG_SOURCE_DIR "/bringup/demo.yaml"},
                                                    {"learned", EXG_SOURCE_DIR "/bringup/learned.yaml"},
                                                    {"guided", EXG_SOURCE_DIR "/bringup/guided.yaml"}};
  return k;
}

struct Tally {
  std::mutex mutex;
  int done = 0, benchmark = 0, successes = 0;
};


// Every ground-truth sample of the episode in flight, gathered on an executor thread
// as the sim publishes them (about 50 per second of sim time while a command runs).
class TruthLog {
 public:
  explicit TruthLog(dds::Participant& pp)
      : executor_(pp),
        reader_(pp, executor_, "exg/sim/ground_truth", dds::QosProfile::state,
                [this](const msg::GroundTruth& g) {
                  std::lock_guard lock(mutex_);
                  samples_.push_back(g);
                  cv_.notify_all();
                },
                4096) {
    executor_.start();
  }
  ~TruthLog() { executor_.stop(); }
  void clear() {
    std::lock_guard lock(mutex_);
    samples_.clear();
  }
  // The samples of `seed`'s last reset on, once the one stamped `end` (the sim clock
  // when the episode's last command ended) has come, waiting at most `limit`.
  // `why_incomplete` says what is missing: that sample, or some between (their
  // sample indices have a gap).
  std::vector<msg::GroundTruth> of(uint64_t seed, const msg::Time& end, milliseconds limit,
                                   std::string& why_incomplete) {
    auto at_or_after = [&](const msg::Time& t) { return t.sec > end.sec || (t.sec == end.sec && t.nanosec >= end.nanosec); };
    auto arrived = [&] {
      return std::any_of(samples_.begin(), samples_.end(),
                         [&](const msg::GroundTruth& g) { return g.seed == seed && at_or_after(g.header.stamp); });
    };
    std::unique_lock lock(mutex_);
    const bool complete = cv_.wait_for(lock, limit, arrived);
    std::vector<msg::GroundTruth> out;
    for (const auto& g : samples_) {
      if (g.seed != seed) continue;
      if (g.sample_index == 0) out.clear();  // a reset: what came before was another attempt
      out.push_back(g);
    }
    why_incomplete.clear();
    if (!complete) why_incomplete = "the last sample of the episode never came";
    for (std::size_t i = 0; i < out.size() && why_incomplete.empty(); ++i)
      if (out[i].sample_index != i)
        why_incomplete = std::to_string(static_cast<long long>(out[i].sample_index) - static_cast<long long>(i)) + " samples lost before sample " +
                         std::to_string(out[i].sample_index);
    return out;
  }

 private:
  dds::Executor executor_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<msg::GroundTruth> samples_;
  dds::Reader<msg::GroundTruth> reader_;
};

json to_json(const msg::EpisodeResult& r, const std::vector<msg::GroundTruth>& truth,
             const results::HoldVerdict& hold, bool success) {
  const msg::GroundTruth before = truth.empty() ? msg::GroundTruth{} : truth.front();
  json j;
  j["seed"] = r.seed;
  j["reposer"] = r.reposer;
  if (!truth.empty()) {  // a system lost before its reset never said what the box was
    j["box_size"] = {before.box_size.x, before.box_size.y, before.box_size.z};
    j["box_mass"] = before.box_mass;
    j["friction"] = before.friction;
    j["placement"] = before.placement;
  }
  j["certification"] = results::to_string(r.certification);
  j["goal_found"] = r.goal_found;
  j["goal_face"] = r.goal_face;
  const auto& g = r.goal_pose;
  j["goal_pose"] = {g.position.x, g.position.y, g.position.z, g.orientation.x, g.orientation.y, g.orientation.z,
                    g.orientation.w};
  // Re-posing: each action (contact, normal, motion, world frame) and the goal flow
  // measured after it; both empty with the baseline reposer.
  j["initial_goal_flow"] = r.initial_goal_flow;
  j["actions"] = json::array();
  j["goal_flow"] = json::array();
  for (const auto& s : r.steps) {
    const auto& a = s.action;
    j["actions"].push_back({{"contact", {a.contact.x, a.contact.y, a.contact.z}},
                            {"normal", {a.normal.x, a.normal.y, a.normal.z}},
                            {"motion", {a.motion.x, a.motion.y, a.motion.z}},
                            {"component", s.component},
                            {"outcome", s.outcome},
                            {"detail", s.detail},
                            {"predicted_goal_flow", s.predicted_goal_flow},
                            {"decision_s", s.decision_time},
                            {"rollouts", s.rollouts},
                            {"grasp_candidates", s.grasp_candidates}});
    j["goal_flow"].push_back(s.goal_flow);
  }
  j["grasp_candidates"] = r.grasp_candidates;
  j["grasp_attempts"] = r.grasp_attempts;
  j["drops"] = r.drops;
  j["executive_grasped"] = r.grasped;
  j["held_s"] = hold.held_s;
  j["max_lift_m"] = hold.max_height_m;  // the box's lowest corner above the floor, at its highest
  j["success"] = success;
  if (!success && r.certification == msg::Certification::UNGRASPABLE)
    j["evaluator"] = hold.held ? "held, but the executive ended the episode as " + r.failure_reason : hold.why_not;
  // What the rule before the hold was sampled looked at: the box's centre against its
  // reset height and the pads at the very end (to compare the two rules on one run).
  j["centre_lift_m"] = truth.empty() ? 0.0 : truth.back().box_pose.position.z - before.box_pose.position.z;
  j["pads_at_end"] = !truth.empty() && truth.back().box_between_pads;
  j["failure_reason"] = r.failure_reason;
  j["failure_detail"] = r.failure_detail;
  json stages = json::object();
  // Stages repeat with each re-posing step: their times add up.
  for (const auto& s : r.stages) stages[s.stage] = stages.value(s.stage, 0.0) + s.seconds;
  j["stage_seconds"] = stages;
  // The moments the executive marked, each with the box where the ground truth had it
  // then (the latest sample not after it): the report draws the scene from these.
  j["moments"] = json::array();
  for (const auto& m : r.moments) {
    const auto not_after = [&](const msg::GroundTruth& sample) {
      return std::tie(sample.header.stamp.sec, sample.header.stamp.nanosec) <= std::tie(m.sim_time.sec, m.sim_time.nanosec);
    };
    const auto at = std::find_if(truth.rbegin(), truth.rend(), not_after);
    if (at == truth.rend()) continue;  // the ground truth of that time never came
    const msg::Pose& b = at->box_pose;
    j["moments"].push_back({{"label", m.label},
                            {"sim_time", m.sim_time.sec + m.sim_time.nanosec * 1e-9},
                            {"arm", m.arm_positions},
                            {"finger_width", m.finger_width},
                            {"box_pose", {b.position.x, b.position.y, b.position.z, b.orientation.x, b.orientation.y,
                                          b.orientation.z, b.orientation.w}}});
  }
  j["interruptions"] = json::array();
  for (const auto& i : r.interruptions)
    j["interruptions"].push_back({{"reason", "component_lost"}, {"stage", i.stage}, {"detail", i.detail}});
  return j;
}

void progress(Tally& t, int total, steady_clock::time_point start) {
  const double elapsed = duration<double>(steady_clock::now() - start).count();
  const double eta = t.done ? elapsed / t.done * (total - t.done) : 0;
  const int width = 30, filled = total ? width * t.done / total : width;
  std::fprintf(stderr, "\r[%s%s] %d/%d  success %d/%d  ETA %.0f s   ", std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), t.done, total, t.successes, t.benchmark, eta);
  std::fflush(stderr);
}

// Another system on this domain (an earlier run still shutting down, or a second exg
// eval) would answer this job's calls too: wait for it to go, or say which it is.
// Only this host's components and those this job starts (`ours`) count: another
// host's share of a cell is meant to be there.
void wait_for_quiet_domain(dds::Participant& pp, const std::string& domain, const std::set<std::string>& ours) {
  dds::Reader<msg::Heartbeat> heartbeats(pp, "exg/heartbeat", dds::QosProfile::sensor, 64);
  std::set<std::string> seen;
  const std::string here = component::host_name();
  auto quiet_for = [&](milliseconds window) {
    bool any = false;
    for (const auto end = steady_clock::now() + window; steady_clock::now() < end;) {
      for (const auto& hb : heartbeats.take())
        if (ours.count(hb.component) || hb.host == here) any = true, seen.insert(hb.component);
      std::this_thread::sleep_for(milliseconds(20));
    }
    return !any;
  };
  if (quiet_for(milliseconds(1000))) return;
  for (const auto deadline = steady_clock::now() + seconds(30); steady_clock::now() < deadline;)
    if (quiet_for(milliseconds(1000))) return;
  std::string who;
  for (const auto& c : seen) who += (who.empty() ? "" : ", ") + c;
  throw CliError("DDS domain " + domain + " is in use by another system (heartbeats from " + who +
                 "); stop it or pick other domains with --domain-base");
}

// The components the launch file starts with these args: another system's would clash
// with them on the domain; those another host runs (a share of a cell on two
// computers, started there) are meant to be there.
std::set<std::string> components_started_by(const EvalOptions& o) {
  std::set<std::string> names;
  for (const auto& p : launch::parse_launch_file(o.launch, launch::parse_arg_overrides(o.launch_args)).processes)
    for (const auto& c : p.components)
      names.insert(component::full_name(c.ns, c.name.empty() ? container::default_name(c.type) : c.name));
  return names;
}

// The output of `command` run in the source tree, trailing newline cut ("" if it fails).
std::string source_tree(const std::string& command) {
  const std::string full = "git -C '" EXG_SOURCE_DIR "' " + command + " 2>/dev/null";
  std::string out;
  if (FILE* f = popen(full.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, f)) out += buf;
    pclose(f);
  }
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

// The depth sensor model the sim ran with, from the file its parameter names (the
// values, not only the path: the file may change after the run).
json depth_sensor_record(const json& provenance) {
  const json* file = nullptr;
  if (provenance.contains("parameters") && provenance["parameters"].contains("sim"))
    if (const auto& sim = provenance["parameters"]["sim"]; sim.contains("depth_sensor_file") && sim["depth_sensor_file"].is_string())
      file = &sim["depth_sensor_file"];
  if (!file) return {{"error", "the sim does not say which depth sensor file it read"}};
  try {
    const sim::DepthSensorModel m = sim::load_depth_sensor(file->get<std::string>());
    if (!m.enabled) return {{"file", *file}, {"noise", false}};
    return {{"file", *file},
            {"noise", m.enabled},
            {"axial_noise_at_1m_m", m.axial_noise_at_1m_m},
            {"lateral_noise_px", m.lateral_noise_px},
            {"edge_jump_m", m.edge_jump_m},
            {"baseline_m", m.baseline_m},
            {"grazing_limit_deg", m.grazing_limit_deg},
            {"dropout", m.dropout},
            {"depth_unit_m", m.depth_unit_m},
            {"calibration_translation_m", m.calibration_translation_m},
            {"calibration_rotation_deg", m.calibration_rotation_deg}};
  } catch (const std::exception& e) {
    return {{"file", *file}, {"error", e.what()}};
  }
}

// What ran: the code, the command, the launch file, and every running component's
// parameters as it answers list_parameters.
json provenance(dds::Participant& pp, const EvalOptions& o) {
  json p;
  p["commit"] = source_tree("rev-parse HEAD");
  p["uncommitted_changes"] = !source_tree("status --porcelain --untracked-files=no").empty();
  p["command"] = o.command;
  p["launch"] = o.launch;
  p["launch_args"] = o.launch_args;
  p["reposer"] = o.reposer;
  p["jobs"] = o.jobs;
  if (!o.shard.empty()) p["shard"] = o.shard;
  p["host"] = component::host_name();
  p["started"] = std::time(nullptr);
  graph::Graph g(pp);
  g.wait(milliseconds(1500));
  const std::string suffix = "/list_parameters/request";
  for (const auto& [topic, info] : g.topics()) {
    if (topic.rfind("exg/", 0) != 0 || !topic.ends_with(suffix) || info.readers.empty()) continue;
    const std::string name = topic.substr(4, topic.size() - suffix.size() - 4);
    try {
      dds::Client<msg::ListParametersRequest, msg::ListParametersReply> list(pp, "exg/" + name + "/list_parameters");
      json params = json::object();
      for (const auto& pi : list.call({}, seconds(5)).params) params[pi.name] = pi.value;
      p["parameters"][name] = params;
    } catch (const std::exception& e) {
      p["parameters"][name] = {{"error", e.what()}};
    }
  }
  p["depth_sensor"] = depth_sensor_record(p);
  return p;
}

void run_job(int job, const std::vector<uint64_t>& seeds, const EvalOptions& o, std::ofstream& out,
             std::ofstream* memory, std::mutex& out_mutex, Tally& tally, int total, steady_clock::time_point start,
             std::atomic<bool>& provenance_written) {
  if (seeds.empty()) return;
  const std::string domain = std::to_string(o.domain_base + job);
  dds::Participant pp("exg/eval", std::stoi(domain));
  wait_for_quiet_domain(pp, domain, components_started_by(o));
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("EXG_DOMAIN=", 0) != 0) env.push_back(*e);
  env.push_back("EXG_DOMAIN=" + domain);
  const std::string log = o.out + ".job" + std::to_string(job) + ".log";
  std::vector<std::string> command{std::string(EXG_BIN_DIR) + "/exg", "launch", o.launch};
  command.insert(command.end(), o.launch_args.begin(), o.launch_args.end());
  const pid_t launcher = start_system(command, env, log);
  // The system stops with the job, however the job ends (done, or an error thrown).
  struct StopOnExit {
    pid_t pid;
    ~StopOnExit() {
      kill(pid, SIGINT);
      waitpid(pid, nullptr, 0);
    }
  } stop_system{launcher};

  const std::string run_service = "exg/executive/run_episode";
  dds::Client<msg::RunEpisodeRequest, msg::RunEpisodeReply> run(pp, run_service);
  TruthLog truth(pp);
  // The executive retries what other lost components interrupt; its own loss is ours
  // to see: a loss of it since `executive_losses` means the system is not whole.
  lifecycle_manager::LossWatch watch(pp);
  uint64_t executive_losses = 0;
  // And its heartbeat, watched here too: a manager respawned as the executive dies may
  // report the loss before our reader matches the new manager's writer.
  lifecycle_manager::HeartbeatWatch executive_beat(pp, "executive", kExecutiveSilence);
  // Up means the executive is active (a lifecycle manager may still be bringing it up).
  dds::Client<msg::GetStateRequest, msg::GetStateReply> state(pp, "exg/executive/get_state");
  auto wait_up = [&](const std::string& why) {
    for (const auto deadline = steady_clock::now() + seconds(60); steady_clock::now() < deadline;) {
      try {
        if (state.call({}, seconds(2)).state == msg::LifecycleStateId::ACTIVE && watch.lost().count("executive") == 0) {
          executive_losses = watch.losses("executive");
          executive_beat.reset();
          return;
        }
      } catch (const dds::ServiceError&) {
      }
      std::this_thread::sleep_for(milliseconds(100));
    }
    throw CliError("job " + std::to_string(job) + ": " + why + " within 60 s (see " + log + ")");
  };
  const auto executive_lost = [&] { return watch.losses("executive") != executive_losses || executive_beat.lost(); };
  wait_up("the system did not come up");
  // The first job whose system is up says what ran, before any job writes a result.
  if (!provenance_written) {
    const json record{{"provenance", provenance(pp, o)}};
    std::lock_guard lock(out_mutex);
    if (!provenance_written.exchange(true)) {
      out << record.dump() + "\n";
      out.flush();
    }
  }
  // Recordings come from a participant of their own, so the eval's own requests are in them.
  std::optional<dds::Participant> recorder_pp;
  if (!o.record_dir.empty()) recorder_pp.emplace("exg/eval/recorder", std::stoi(domain));
  for (uint64_t seed : seeds) {
    if (interrupted()) break;
    msg::RunEpisodeReply rep;
    const std::string recording_path = o.record_dir + "/episode_" + std::to_string(seed) + ".mcap";
    std::optional<bag::BackgroundRecording> recording;
    json lost_executive = json::array();  // attempts cut short by the executive's own loss
    for (int attempt = 0;; ++attempt) {
      if (executive_lost()) wait_up("the executive was lost and not restored");  // between episodes
      truth.clear();  // what came before this attempt
      recording.reset();  // a new attempt records afresh
      if (recorder_pp)
        recording.emplace(*recorder_pp, recording_path, [](const std::string& w) { std::cerr << "warning: " << w << "\n"; });
      try {
        rep = run.call(msg::RunEpisodeRequest{{}, seed, o.reposer, 0}, seconds(600), executive_lost);
        break;
      } catch (const dds::ServiceError& e) {
        if (e.kind() != dds::ServiceError::Kind::abandoned) throw;
        lost_executive.push_back(
            {{"reason", "component_lost"},
             {"stage", "run_episode"},
             {"detail", watch.losses("executive") != executive_losses ? watch.last_loss("executive") : executive_beat.why()}});
        if (attempt == 1) {  // lost twice: the seed's line says so
          rep.result.seed = seed;
          rep.result.reposer = o.reposer;
          rep.result.failure_reason = "component_lost";
          rep.result.failure_detail = "the executive was lost twice";
          break;
        }
        wait_up("the executive was lost and not restored");
      }
    }
    if (!rep.status.ok && rep.result.failure_reason != "component_lost")  // the request itself is wrong
      throw CliError("episode " + std::to_string(seed) + ": the executive refused it: " + rep.status.message);
    // Success: a benchmark episode the executive ended holding the box, and the ground
    // truth, every sample of it, says the box was held.
    std::string incomplete;
    const bool started = rep.result.sim_end.sec != 0 || rep.result.sim_end.nanosec != 0;
    const std::vector<msg::GroundTruth> seen =
        truth.of(seed, rep.result.sim_end, started ? seconds(10) : milliseconds(500), incomplete);
    results::HoldVerdict hold = results::judge_hold(seen);
    if (!incomplete.empty()) hold = {false, 0, hold.max_height_m, "the ground truth is incomplete: " + incomplete};
    // Closes the file once the reply we have is in it too (it comes to the recorder's
    // participant a moment later; up to 2 s, as an episode cut short has none).
    const std::string recording_error = recording ? recording->finish_after(dds::reply_topic(run_service), seconds(2)) : "";
    recording.reset();
    const bool success = rep.result.certification == msg::Certification::UNGRASPABLE && hold.held &&
                         rep.result.failure_reason.empty();
    json line = to_json(rep.result, seen, hold, success);
    line["job"] = job;
    if (recorder_pp) line["recording"] = recording_path;
    if (!recording_error.empty()) line["recording_error"] = recording_error;
    for (auto& i : lost_executive) line["interruptions"].push_back(i);
    {
      std::lock_guard lock(out_mutex);
      out << line.dump() + "\n";  // one write: a kill cannot leave a line without its end
      out.flush();
    }
    std::lock_guard lock(tally.mutex);
    if (memory) {  // under the tally's lock: `episodes` counts this job's and the others'
      json m{{"episodes", tally.done + 1}, {"job", job}, {"seed", seed}, {"rss_kib", json::object()}};
      for (const auto& p : tree_memory(launcher)) m["rss_kib"][p.name] = p.rss_kib;
      for (const auto& p : tree_memory(getpid())) {
        m["rss_kib"]["exg eval"] = p.rss_kib;
        break;  // the first is exg eval itself; its children are the systems
      }
      *memory << m.dump() << "\n";
      memory->flush();
    }
    ++tally.done;
    tally.benchmark += rep.result.certification != msg::Certification::GRASPABLE;
    tally.successes += success;
    progress(tally, total, start);
  }
}

void eval(const EvalOptions& o) {
  install_interrupt_handler();
  std::set<uint64_t> done;
  if (o.resume && std::filesystem::exists(o.out)) {
    // A run killed mid-write leaves a partial last line: cut it off, its seed runs
    // again. Any other bad line is an error (read_results names it).
    const results::ResultsFile earlier = results::read_results(o.out);
    if (earlier.torn_last_line) {
      std::ifstream raw(o.out, std::ios::binary);
      const std::string all((std::istreambuf_iterator<char>(raw)), std::istreambuf_iterator<char>());
      const auto last_newline = all.rfind('\n');
      std::filesystem::resize_file(o.out, last_newline == std::string::npos ? 0 : last_newline + 1);
      std::fprintf(stderr, "%s: cut a torn last line (its seed runs again)\n", o.out.c_str());
    }
    for (const auto& line : earlier.lines) done.insert(line["seed"].get<uint64_t>());
  } else if (std::ifstream(o.out).good()) {
    throw CliError(o.out + " exists; use --resume to continue it or remove it");
  }
  std::vector<std::vector<uint64_t>> per_job(o.jobs);
  int total = 0;
  std::vector<uint64_t> seeds = o.seeds;
  if (seeds.empty())
    for (int k = 0; k < o.episodes; ++k) seeds.push_back(o.seed + k);
  if (!o.shard.empty()) seeds = results::shard_of(seeds, results::parse_shard(o.shard));
  for (uint64_t s : seeds) {
    if (done.count(s)) continue;
    per_job[total++ % o.jobs].push_back(s);
  }
  std::filesystem::create_directories(std::filesystem::path(o.out).parent_path().empty()
                                          ? "." : std::filesystem::path(o.out).parent_path());
  if (!o.record_dir.empty()) std::filesystem::create_directories(o.record_dir);
  const bool fresh = !std::filesystem::exists(o.out);
  std::ofstream out(o.out, std::ios::app);
  std::unique_ptr<std::ofstream> memory;
  if (!o.memory.empty()) memory = std::make_unique<std::ofstream>(o.memory, o.resume ? std::ios::app : std::ios::trunc);
  std::mutex out_mutex;
  Tally tally;
  std::atomic<bool> provenance_written{false};
  const auto start = steady_clock::now();
  std::vector<std::thread> jobs;
  std::vector<std::string> errors(o.jobs);
  for (int j = 0; j < o.jobs; ++j)
    jobs.emplace_back([&, j] {
      try {
        run_job(j, per_job[j], o, out, memory.get(), out_mutex, tally, total, start, provenance_written);
      } catch (const std::exception& e) {
        errors[j] = e.what();
      }
    });
  for (auto& t : jobs) t.join();
  std::fprintf(stderr, "\n");
  if (const auto failed = std::find_if(errors.begin(), errors.end(), [](const std::string& e) { return !e.empty(); });
      failed != errors.end()) {
    // A run that wrote nothing (refused a busy domain, say) leaves no file behind that
    // the next run would be refused for ("exists; use --resume").
    out.close();
    if (fresh && std::filesystem::file_size(o.out) == 0) std::filesystem::remove(o.out);
    throw CliError(*failed);
  }

  // Summary over the whole file (resumed runs included).
  std::fputs(results::format_summary(results::summarize(results::read_results(o.out).lines)).c_str(), stdout);
}

}  // namespace

void add_eval_commands(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  auto* e = app.add_subcommand("eval", "run seeded episodes and write one JSON line each");
  auto* first = e->add_option("--seed", o->seed, "first seed")->capture_default_str()->check(CLI::NonNegativeNumber);
  auto* count = e->add_option("--episodes", o->episodes, "how many episodes")->capture_default_str()
                    ->check(CLI::PositiveNumber);
  e->add_option("--seeds", o->seeds, "these seeds instead, e.g. 12,40,41 (an earlier run's failures)")
      ->check(CLI::NonNegativeNumber)
      ->delimiter(',')->excludes(first)->excludes(count);
  e->add_option("--shard", o->shard,
                "K/N: run only this share of the seeds, every N-th from the K-th (one per host; exg report merges "
                "the shards' files)")
      ->check([](const std::string& k) {
        try {
          results::parse_shard(k);
          return std::string();
        } catch (const std::invalid_argument& bad) {
          return std::string(bad.what());
        }
      });
  e->add_option("--reposer", o->reposer, "reposer to use: none (grasp at once), mpc, learned or guided")->capture_default_str();
  e->add_option("--jobs", o->jobs, "episodes at a time, each with its own system and DDS domain")
      ->capture_default_str()->check(CLI::Range(1, 16));
  e->add_option("--out", o->out, "results file (JSON lines)")->capture_default_str();
  e->add_flag("--resume", o->resume, "skip seeds already in the results file");
  e->add_option("--domain-base", o->domain_base, "DDS domain of job 0; job j uses base + j")->capture_default_str();
  e->add_option("--record", o->record_dir,
                "record every topic of each episode into DIR/episode_<seed>.mcap (exg bag info|play, Foxglove)");
  e->add_option("--memory", o->memory,
                "also write every process's resident memory after each episode here (JSON lines)");
  e->add_option("--launch-arg", o->launch_args,
                "an arg of the launch file, name:=value (repeatable), e.g. checkpoint:=out/train/checkpoint.pt")
      ->check([](const std::string& a) {
        return a.find(":=") == std::string::npos ? std::string("expected name:=value") : std::string();
      });
  auto* launch = e->add_option("--launch", o->launch,
                               "launch file of the system each job starts (with --reposer learned: bringup/learned.yaml)")
                     ->capture_default_str()->check(CLI::ExistingFile);
  e->callback([o, launch] {
    // Refused before anything starts: a reposer no launch file serves.
    const auto known = known_reposers().find(o->reposer);
    if (known == known_reposers().end()) {
      std::string names;
      for (const auto& [k, file] : known_reposers()) names += (names.empty() ? "" : ", ") + k;
      throw CliError("unknown reposer '" + o->reposer + "' (known: " + names + ")");
    }
    // The default system re-poses with reposer_mpc; the learned one is in its own file.
    if (launch->count() == 0) o->launch = known->second;
    o->command = command_line();
    eval(*o);
  });
}

}  // namespace exg::cli
