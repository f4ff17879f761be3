// lifecycle_manager::LifecycleManager — brings an ordered list of components up
// (configure, activate in order) and down (reverse), watches their heartbeats,
// restores a respawned component to the state it had, and swaps which component
// serves a role: a swap is a transaction (the new component must appear and configure
// before the old one is touched, and any failure leaves the old one active again).
// What it restores is the component's real state, not the manager's plan: it follows
// every component's transition events, whoever asked (`exg lifecycle set`, a
// swap), and its parameter events, and a respawned component gets its runtime
// parameter values back before it is brought to that state. Events go out on
// exg/<name>/events; swaps are served on exg/<name>/swap. All DDS calls to managed components happen on one worker
// thread, so the manager's own services stay responsive while it waits.
#include <csignal>
#include <deque>
#include <future>
#include <optional>
#include <set>

#include <unistd.h>

#include "components/lifecycle_manager/liveliness.hpp"
#include "runtime/component/registry.hpp"
#include "runtime/launch/proc_file.hpp"

namespace exg::lifecycle_manager {

using namespace exg::msg;
using component::CallbackReturn;
using component::State;
using component::Transition;
using ChangeStateClient = dds::Client<ChangeStateRequest, ChangeStateReply>;
using GetStateClient = dds::Client<GetStateRequest, GetStateReply>;
using SetParameterClient = dds::Client<SetParameterRequest, SetParameterReply>;

class LifecycleManager : public component::Component {
 public:
  explicit LifecycleManager(const component::ComponentOptions& options) : Component(options) {
    publishes("events");
    serves("swap");
    // Any component it is given: the names come with the parameters, at configure.
    for (const char* t : {"exg/heartbeat", "exg/*/transition_event", "exg/*/parameter_event"}) subscribes(t);
    for (const char* s : {"exg/*/change_state", "exg/*/get_state", "exg/*/set_parameter"}) calls(s);
    params().declare("components", std::vector<std::string>{}, "full names of the managed components, in bring-up order");
    params().declare("autostart", true, "configure and activate the components when the manager activates");
    params().declare("heartbeat_timeout_s", 1.0, "a component is lost after this long without a heartbeat", 0.1, 60.0);
    params().declare("watchdog_timeout_s", 10.0,
                     "kill (SIGKILL) a component's process, on this host, after this long without a heartbeat, so "
                     "that its launcher respawns it and a stall recovers as a crash does (systemd's WatchdogSec); 0: "
                     "never",
                     0.0, 3600.0);
    params().declare("respawn_timeout_s", 30.0, "how long to wait for a lost component to come back", 0.0, 3600.0);
    params().declare("service_timeout_s", 5.0, "timeout of each lifecycle call to a component", 0.1, 600.0);
    params().declare("startup_timeout_s", 30.0, "how long to wait at bring-up for a component to appear", 0.1, 3600.0);
    component::ParamDecl order{"swap_order", std::string("deactivate_first"),
                               "in a swap, deactivate the old component before activating the new (never both "
                               "active: two reposers would both answer a proposal) or activate the new first (never "
                               "neither)",
                               std::nullopt, std::nullopt, {"deactivate_first", "activate_first"}};
    params().declare(std::move(order));
  }

 protected:
  CallbackReturn on_configure() override {
    managed_ = param<std::vector<std::string>>("components");
    tracker_ = std::make_unique<LivelinessTracker>(ms("heartbeat_timeout_s"));
    for (const auto& c : managed_) watch(c);
    heartbeats_ = std::make_unique<dds::Reader<Heartbeat>>(participant(), "exg/heartbeat", dds::QosProfile::sensor, 64);
    // Kept for late joiners: a watcher whose reader matches after an event was
    // written (this manager was just respawned) still hears of the loss.
    events_ = make_writer<ManagerEvent>("events", dds::QosProfile::state, 64);
    swap_ = make_service<SwapRequest, SwapReply>("swap", [this](const SwapRequest& req) { return on_swap(req); });
    return CallbackReturn::SUCCESS;
  }

  CallbackReturn on_activate() override {
    stop_ = false;
    if (param<bool>("autostart")) {
      enqueue([this] {
        for (const auto& c : managed_) {
          desired_[c] = State::ACTIVE;
          if (!drive(c, State::ACTIVE, ms("startup_timeout_s"))) return;
        }
        log().info("all {} components active", managed_.size());
      });
    }
    worker_ = std::thread([this] { work(); });
    return CallbackReturn::SUCCESS;
  }

  CallbackReturn on_deactivate() override {
    stop_worker();
    return CallbackReturn::SUCCESS;
  }

  CallbackReturn on_cleanup() override {
    swap_.reset();
    events_.reset();
    heartbeats_.reset();
    clients_.clear();
    state_clients_.clear();
    param_clients_.clear();
    transition_events_.clear();
    parameter_events_.clear();
    return CallbackReturn::SUCCESS;
  }

  CallbackReturn on_shutdown() override {
    stop_worker();
    // Tear down in reverse order; skip components that are gone. This host's go with
    // it (finalized: their processes end with the launch); another host's processes
    // outlive this manager, so theirs are cleaned up to unconfigured, ready for the
    // next manager to bring up (finalized is for good). Their calls are kept short:
    // the launcher gives a stopping process 5 s, and a component left half-way (a slow
    // link) is still brought up by the next manager from whatever state it is in.
    if (tracker_) {
      for (auto it = managed_.rbegin(); it != managed_.rend(); ++it) {
        if (!tracker_->alive(*it)) continue;
        const auto beat = last_heartbeat_.find(*it);
        const bool elsewhere = beat != last_heartbeat_.end() && beat->second.first.host != host_;
        if (elsewhere) drive(*it, State::UNCONFIGURED, std::chrono::seconds(1), std::chrono::milliseconds(500));
        else drive(*it, State::FINALIZED, std::chrono::seconds(1));
      }
    }
    return CallbackReturn::SUCCESS;
  }

 private:
  std::chrono::milliseconds ms(const std::string& p) const {
    return std::chrono::milliseconds(static_cast<int64_t>(param<double>(p) * 1000));
  }

  void watch(const std::string& c) {
    tracker_->watch(c);
    if (!clients_.count(c)) {
      clients_[c] = std::make_unique<ChangeStateClient>(participant(), "exg/" + c + "/change_state");
      state_clients_[c] = std::make_unique<GetStateClient>(participant(), "exg/" + c + "/get_state");
      param_clients_[c] = std::make_unique<SetParameterClient>(participant(), "exg/" + c + "/set_parameter");
      transition_events_[c] = std::make_unique<dds::Reader<TransitionEvent>>(
          participant(), "exg/" + c + "/transition_event", dds::QosProfile::state, 16);
      parameter_events_[c] = std::make_unique<dds::Reader<ParameterEvent>>(
          participant(), "exg/" + c + "/parameter_event", dds::QosProfile::state, 64);
    }
  }

  void event(const std::string& c, ManagerEventKind kind, const std::string& detail) {
    ManagerEvent e{component::now_msg_time(), c, kind, detail};
    if (events_) events_->write(e);
  }

  void enqueue(std::function<void()> job) {
    std::lock_guard lock(jobs_mutex_);
    jobs_.push_back(std::move(job));
  }

  void stop_worker() {
    stop_ = true;
    if (worker_.joinable()) worker_.join();
  }

  // Brings `c` to `goal` with lifecycle calls, each waited for at most `call_timeout`.
  // Returns false (and reports, and leaves the reason in failure_) on failure.
  bool drive(const std::string& c, State goal, std::chrono::milliseconds discovery_timeout) {
    return drive(c, goal, discovery_timeout, ms("service_timeout_s"));
  }
  bool drive(const std::string& c, State goal, std::chrono::milliseconds discovery_timeout,
             std::chrono::milliseconds call_timeout) {
    failure_.clear();
    ChangeStateClient& client = *clients_.at(c);
    if (!client.wait_for_server(discovery_timeout)) {
      failure_ = "'" + c + "' did not appear within " + seconds_text(discovery_timeout);
      log().error("component {}", failure_);
      event(c, ManagerEventKind::RESTORE_FAILED, "not found");
      return false;
    }
    State now = current_.count(c) ? current_[c] : tracker_->state(c);
    if (now == State::UNKNOWN) {
      // Not heard from yet (this manager was just started, perhaps respawned while
      // the components ran on): ask rather than assume it is unconfigured.
      try {
        now = state_clients_.at(c)->call({}, call_timeout).state;
      } catch (const dds::ServiceError&) {
        now = State::UNCONFIGURED;
      }
    }
    if (now == State::UNKNOWN) now = State::UNCONFIGURED;
    for (int attempt = 0; attempt < 2 && now != goal; ++attempt) {
      for (Transition t : component::path(now, goal)) {
        ChangeStateRequest req;
        req.transition = t;
        req.requester = full_name();
        ChangeStateReply rep;
        bool late = false;
        try {
          rep = client.call(req, call_timeout);
        } catch (const dds::ServiceError& e) {
          // Slow is not failed: a configure that loads models on a busy machine can take
          // longer than one call's timeout. Wait for where it settles, then go on from there.
          const std::optional<State> settled =
              e.kind() == dds::ServiceError::Kind::timeout ? settled_state(c, discovery_timeout) : std::nullopt;
          if (!settled) {
            failure_ = std::string(component::to_string(t)) + " of '" + c + "': " + e.what();
            log().error("{}", failure_);
            event(c, ManagerEventKind::RESTORE_FAILED, e.what());
            return false;
          }
          log().warn("{} of '{}' answered late; it is {}", component::to_string(t), c, component::to_string(*settled));
          current_[c] = now = *settled;
          late = true;
        } catch (const std::exception& e) {
          failure_ = std::string(component::to_string(t)) + " of '" + c + "': " + e.what();
          log().error("{}", failure_);
          event(c, ManagerEventKind::RESTORE_FAILED, e.what());
          return false;
        }
        if (late) break;  // re-plan from the state it settled in
        current_[c] = now = rep.state;
        if (rep.outcome == "REJECTED") break;  // our idea of its state was stale: re-plan from the reply
        if (!rep.status.ok) {
          failure_ = std::string(component::to_string(t)) + " of '" + c + "' " + rep.outcome + ": " + rep.status.message;
          log().error("{}", failure_);
          event(c, ManagerEventKind::RESTORE_FAILED, rep.outcome + ": " + rep.status.message);
          return false;
        }
        event(c, ManagerEventKind::TRANSITIONED,
              std::string(component::to_string(t)) + " -> " + std::string(component::to_string(now)));
      }
    }
    if (now != goal && failure_.empty())
      failure_ = "'" + c + "' is " + std::string(component::to_string(now)) + ", not " + std::string(component::to_string(goal));
    return now == goal;
  }

  // The primary state `c` settles in (a transition in flight answers no other call
  // until it ends), asking until `deadline_in` runs out; nullopt if it never answers.
  std::optional<State> settled_state(const std::string& c, std::chrono::milliseconds deadline_in) {
    const auto deadline = std::chrono::steady_clock::now() + deadline_in;
    while (std::chrono::steady_clock::now() < deadline && !stop_) {
      try {
        const State s = state_clients_.at(c)->call({}, ms("service_timeout_s")).state;
        if (stable(s)) return s;
      } catch (const dds::ServiceError&) {
      }
    }
    return std::nullopt;
  }

  // A swap's whole budget: the caller's timeout less a margin for the reply, or four
  // lifecycle calls when the caller gives none.
  std::chrono::milliseconds swap_budget(const SwapRequest& req) const {
    if (req.timeout_s <= 0) return 4 * ms("service_timeout_s");
    const auto asked = std::chrono::milliseconds(static_cast<int64_t>(req.timeout_s * 1000));
    return std::max(asked * 8 / 10, asked - std::chrono::milliseconds(500));
  }

  SwapReply on_swap(const SwapRequest& req) {
    if (req.from == req.to) throw std::invalid_argument("swap needs two different components");
    auto done = std::make_shared<std::promise<std::string>>();
    auto result = done->get_future();
    const auto budget = swap_budget(req);
    const auto deadline = Clock::now() + budget;
    enqueue([this, req, done, deadline] { done->set_value(swap(req.from, req.to, deadline)); });
    // The worker may be busy with another job first; the reply must still come in time.
    if (result.wait_until(deadline + std::chrono::milliseconds(200)) != std::future_status::ready)
      throw std::runtime_error("swap of '" + req.from + "' for '" + req.to + "' did not finish within " +
                               seconds_text(budget) + " (the manager was busy; see its log)");
    const std::string error = result.get();
    if (!error.empty()) throw std::runtime_error(error);
    SwapReply rep;
    rep.status.ok = true;
    return rep;
  }

  // The swap itself, on the worker: "" on success, else the reason, with `from` active
  // again (or as it was) and `to` back where it was.
  std::string swap(const std::string& from, const std::string& to, Clock::time_point deadline) {
    if (std::find(managed_.begin(), managed_.end(), from) == managed_.end())
      return "'" + from + "' is not managed by this manager";
    const auto left = [&] {
      return std::max(std::chrono::milliseconds(1),
                      std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
    };
    const auto call = [&] { return std::min(ms("service_timeout_s"), left()); };
    const bool new_member = std::find(managed_.begin(), managed_.end(), to) == managed_.end();
    if (new_member) watch(to);
    const State from_was = current_.count(from) ? current_[from] : State::ACTIVE;
    // Keep time to put things back: the new component gets under half of what is left
    // to appear and configure.
    if (!drive(to, State::INACTIVE, left() * 4 / 10, call())) {
      const std::string why = failure_;
      if (new_member) tracker_->unwatch(to);
      return "swap refused, '" + from + "' left " + std::string(component::to_string(from_was)) + ": " + why;
    }
    std::string why;
    const bool deactivate_first = param<std::string>("swap_order") == "deactivate_first";
    if (deactivate_first) {
      if (from_was == State::ACTIVE && !drive(from, State::INACTIVE, call(), call())) why = failure_;
      else if (!drive(to, State::ACTIVE, call(), call())) why = failure_;
    } else {
      if (!drive(to, State::ACTIVE, call(), call())) why = failure_;
      else if (from_was == State::ACTIVE && !drive(from, State::INACTIVE, call(), call())) why = failure_;
    }
    if (why.empty()) {
      if (new_member) managed_.insert(std::find(managed_.begin(), managed_.end(), from) + 1, to);
      desired_[from] = State::INACTIVE;
      desired_[to] = State::ACTIVE;
      log().info("swapped '{}' for '{}'", from, to);
      event(to, ManagerEventKind::SWAPPED, "replaced " + from);
      return "";
    }
    // Roll back: the new one out of service first (deactivate_first never has both active).
    const bool to_back = drive(to, State::INACTIVE, call(), call());
    const bool from_back = from_was != State::ACTIVE || drive(from, State::ACTIVE, call(), call());
    if (new_member) tracker_->unwatch(to);
    log().error("swap of '{}' for '{}' failed ({}); rolled back: '{}' {}, '{}' {}", from, to, why, from,
                from_back ? "active" : "NOT active", to, to_back ? "inactive" : "not inactive");
    const std::string after = from_back ? "'" + from + "' is active again"
                                        : "'" + from + "' could NOT be reactivated: " + failure_;
    return "swap failed and was rolled back (" + after + "): " + why;
  }

  static bool stable(State s) {
    return s == State::UNCONFIGURED || s == State::INACTIVE || s == State::ACTIVE || s == State::FINALIZED;
  }

  // Someone else changed a component's state (`exg lifecycle set`, a script): that is
  // the state to restore it to from now on. The manager's own transitions and a
  // container's (loading a respawned process) are not anyone's wish to follow.
  void follow_events() {
    for (auto& [c, reader] : transition_events_) {
      for (const TransitionEvent& e : reader->take()) {
        if (e.requester == full_name() || e.requester.rfind("container ", 0) == 0) continue;
        const uint64_t known = tracker_->incarnation(c);
        if (e.outcome != "SUCCESS" || !stable(e.goal_state) || (known != 0 && e.incarnation != known)) continue;
        if (!desired_.count(c) || desired_[c] != e.goal_state)
          log().info("following '{}' to {} ({} by {})", c, component::to_string(e.goal_state),
                     component::to_string(e.transition), e.requester);
        desired_[c] = e.goal_state;
      }
    }
    for (auto& [c, reader] : parameter_events_)
      for (const ParameterEvent& e : reader->take()) overrides_[c][e.name] = e.value;
  }

  // Gives a respawned component the values set at runtime in its earlier life.
  void restore_parameters(const std::string& c) {
    follow_events();  // a change made just before the loss
    const auto it = overrides_.find(c);
    if (it == overrides_.end()) return;
    if (!param_clients_.at(c)->wait_for_server(ms("service_timeout_s"))) return;  // drive() reports it
    for (const auto& [name, value] : it->second) {
      SetParameterRequest req;
      req.name = name;
      req.value = value;
      try {
        const auto rep = param_clients_.at(c)->call(req, ms("service_timeout_s"));
        if (rep.status.ok) log().info("restored parameter {} of '{}' to {}", name, c, value);
        else log().error("could not restore parameter {} of '{}' to {}: {}", name, c, value, rep.status.message);
      } catch (const std::exception& e) {
        log().error("could not restore parameter {} of '{}' to {}: {}", name, c, value, e.what());
      }
    }
  }

  // A host gone silent (its link down, its power off) loses every component on it at
  // once: said once for the host, beside each component's LOST, and again when it is
  // heard from.
  void report_silent_hosts(Clock::time_point now) {
    const auto timeout = std::chrono::duration<double>(param<double>("heartbeat_timeout_s"));
    std::map<std::string, std::pair<std::string, bool>> hosts;  // host -> (its components, all silent)
    for (const auto& [c, last] : last_heartbeat_) {
      if (!tracker_->watched(c)) continue;  // swapped out since
      auto [it, fresh] = hosts.try_emplace(last.first.host, "", true);
      it->second.first += (fresh ? "" : ", ") + c;
      it->second.second = it->second.second && now - last.second > timeout;
    }
    for (const auto& [host, of] : hosts) {
      const auto& [components, all_lost] = of;
      if (all_lost && silent_hosts_.insert(host).second)
        log().error("host '{}' went silent: nothing heard from any of its components ({})", host, components);
      else if (!all_lost && silent_hosts_.erase(host))
        log().warn("host '{}' is heard from again", host);
    }
  }

  // The watchdog: a process whose heartbeat stopped but which has not exited (stopped,
  // deadlocked, swapping) is killed, so the launcher respawns it and the respawn is
  // restored like any other. Only processes of this host that are exgrasp containers.
  void kill_stalled(Clock::time_point now) {
    const auto limit = ms("watchdog_timeout_s");
    if (limit <= std::chrono::milliseconds(0)) return;
    for (auto& [c, last] : last_heartbeat_) {
      const auto& [hb, at] = last;
      if (now - at < std::chrono::duration<double>(limit) || killed_.count(hb.incarnation)) continue;
      killed_.insert(hb.incarnation);
      const pid_t pid = static_cast<pid_t>(hb.pid);
      const std::string cmdline = launch::read_proc_file(pid, "cmdline");
      const std::string argv0 = cmdline.substr(0, cmdline.find('\0'));
      if (hb.host == host_ && argv0.empty()) continue;  // it exited: the launcher respawns it or not
      if (hb.host != host_ || pid == getpid() || !argv0.ends_with("exg_container")) {
        log().warn("component '{}' silent for {}; its process (pid {} on {}) is not a container of this host: "
                   "left to whoever runs it", c, seconds_text(limit), pid, hb.host);
        continue;
      }
      log().error("component '{}' silent for {} but its process (pid {}) is still there: killing it so that it "
                  "is respawned", c, seconds_text(limit), pid);
      if (kill(pid, SIGKILL) == 0)
        event(c, ManagerEventKind::KILLED_STALLED,
              "no heartbeat for " + seconds_text(limit) + "; killed pid " + std::to_string(pid));
    }
  }

  void work() {
    std::map<std::string, Clock::time_point> lost_since;
    while (!stop_) {
      const auto now = Clock::now();
      std::vector<LivelinessChange> changes;
      for (const Heartbeat& hb : heartbeats_->take()) {
        auto c = tracker_->on_heartbeat(hb.component, hb.incarnation, hb.state, now);
        changes.insert(changes.end(), c.begin(), c.end());
        if (tracker_->watched(hb.component) && !lost_since.count(hb.component)) current_[hb.component] = hb.state;
        if (tracker_->watched(hb.component)) last_heartbeat_[hb.component] = {hb, now};
      }
      follow_events();
      auto lost = tracker_->check(now);
      changes.insert(changes.end(), lost.begin(), lost.end());
      for (const auto& ch : changes) {
        switch (ch.event) {
          case LivelinessEvent::lost:
            log().error("component '{}' lost: no heartbeat for {:.1f} s", ch.component,
                        param<double>("heartbeat_timeout_s"));
            event(ch.component, ManagerEventKind::LOST, "no heartbeat");
            lost_since[ch.component] = now;
            break;
          case LivelinessEvent::respawned:
          case LivelinessEvent::returned: {
            if (ch.event == LivelinessEvent::respawned && !lost_since.count(ch.component)) {
              // Restarted faster than the heartbeat timeout: the old process is lost all the same.
              log().error("component '{}' lost: its process was restarted", ch.component);
              event(ch.component, ManagerEventKind::LOST, "process restarted");
            }
            lost_since.erase(ch.component);
            current_[ch.component] = ch.state;
            const State goal = desired_.count(ch.component) ? desired_[ch.component] : ch.state;
            log().warn("component '{}' {} in state {}; restoring {}", ch.component,
                       ch.event == LivelinessEvent::respawned ? "respawned" : "came back",
                       component::to_string(ch.state), component::to_string(goal));
            const std::string c = ch.component;
            enqueue([this, c, goal] {
              restore_parameters(c);
              if (drive(c, goal, ms("service_timeout_s")))
                event(c, ManagerEventKind::RESTORED, "back to " + std::string(component::to_string(goal)));
            });
            break;
          }
        }
      }
      report_silent_hosts(now);
      kill_stalled(now);
      for (auto it = lost_since.begin(); it != lost_since.end();) {
        if (now - it->second > ms("respawn_timeout_s")) {
          log().error("component '{}' did not come back within {:.1f} s", it->first, param<double>("respawn_timeout_s"));
          event(it->first, ManagerEventKind::RESTORE_FAILED, "not respawned");
          it = lost_since.erase(it);
        } else {
          ++it;
        }
      }
      std::function<void()> job;
      {
        std::lock_guard lock(jobs_mutex_);
        if (!jobs_.empty()) {
          job = std::move(jobs_.front());
          jobs_.pop_front();
        }
      }
      if (job) job();
      else std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  static std::string seconds_text(std::chrono::milliseconds d) {
    return fmt::format("{:.1f} s", d.count() / 1e3);
  }

  std::vector<std::string> managed_;
  std::string failure_;  // why the last drive() failed; worker only
  std::map<std::string, std::pair<Heartbeat, Clock::time_point>> last_heartbeat_;  // with when it came
  std::set<std::string> silent_hosts_;  // reported as silent, not heard from since
  std::set<uint64_t> killed_;  // incarnations the watchdog killed (once each)
  const std::string host_ = component::host_name();  // as components put it in their heartbeats
  std::unique_ptr<LivelinessTracker> tracker_;
  std::map<std::string, std::unique_ptr<ChangeStateClient>> clients_;
  std::map<std::string, std::unique_ptr<GetStateClient>> state_clients_;
  std::map<std::string, std::unique_ptr<SetParameterClient>> param_clients_;
  std::map<std::string, std::unique_ptr<dds::Reader<TransitionEvent>>> transition_events_;
  std::map<std::string, std::unique_ptr<dds::Reader<ParameterEvent>>> parameter_events_;
  std::map<std::string, std::map<std::string, std::string>> overrides_;  // component -> parameter -> YAML value
  std::map<std::string, State> desired_;
  std::map<std::string, State> current_;  // only touched by the worker (and on_shutdown after it stopped)
  std::unique_ptr<dds::Reader<Heartbeat>> heartbeats_;
  std::unique_ptr<dds::Writer<ManagerEvent>> events_;
  std::unique_ptr<dds::Service<SwapRequest, SwapReply>> swap_;
  std::thread worker_;
  std::atomic<bool> stop_{false};
  std::mutex jobs_mutex_;
  std::deque<std::function<void()>> jobs_;
};

}  // namespace exg::lifecycle_manager

EXG_REGISTER_COMPONENT(exg::lifecycle_manager::LifecycleManager, "lifecycle_manager::LifecycleManager")
