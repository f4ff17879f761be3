// lifecycle_manager::LifecycleManager — brings an ordered list of components up
// (configure, activate in order) and down (reverse), watches their heartbeats,
// restores a respawned component to the state it had, and swaps which component
// serves a role. Events go out on exg/<name>/events; swaps are served on
// exg/<name>/swap. All DDS calls to managed components happen on one worker
// thread, so the manager's own services stay responsive while it waits.
#include <deque>
#include <future>
#include <optional>

#include "components/lifecycle_manager/liveliness.hpp"
#include "runtime/component/registry.hpp"

namespace exg::lifecycle_manager {

using namespace exg::msg;
using component::CallbackReturn;
using component::State;
using component::Transition;
using ChangeStateClient = dds::Client<ChangeStateRequest, ChangeStateReply>;
using GetStateClient = dds::Client<GetStateRequest, GetStateReply>;

class LifecycleManager : public component::Component {
 public:
  explicit LifecycleManager(const component::ComponentOptions& options) : Component(options) {
    params().declare("components", std::vector<std::string>{}, "full names of the managed components, in bring-up order");
    params().declare("autostart", true, "configure and activate the components when the manager activates");
    params().declare("heartbeat_timeout_s", 1.0, "a component is lost after this long without a heartbeat", 0.1, 60.0);
    params().declare("respawn_timeout_s", 30.0, "how long to wait for a lost component to come back", 0.0, 3600.0);
    params().declare("service_timeout_s", 5.0, "timeout of each lifecycle call to a component", 0.1, 600.0);
    params().declare("startup_timeout_s", 30.0, "how long to wait at bring-up for a component to appear", 0.1, 3600.0);
  }

 protected:
  CallbackReturn on_configure() override {
    managed_ = param<std::vector<std::string>>("components");
    tracker_ = std::make_unique<LivelinessTracker>(ms("heartbeat_timeout_s"));
    for (const auto& c : managed_) watch(c);
    heartbeats_ = std::make_unique<dds::Reader<Heartbeat>>(participant(), "exg/heartbeat", dds::QosProfile::sensor, 64);
    events_ = make_writer<ManagerEvent>("events", dds::QosProfile::command);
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
    return CallbackReturn::SUCCESS;
  }

  CallbackReturn on_shutdown() override {
    stop_worker();
    // Tear down in reverse order; skip components that are gone.
    if (tracker_) {
      for (auto it = managed_.rbegin(); it != managed_.rend(); ++it)
        if (tracker_->alive(*it)) drive(*it, State::FINALIZED, std::chrono::seconds(1));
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

  // Brings `c` to `goal` with lifecycle calls. Returns false (and reports) on failure.
  bool drive(const std::string& c, State goal, std::chrono::milliseconds discovery_timeout) {
    ChangeStateClient& client = *clients_.at(c);
    if (!client.wait_for_server(discovery_timeout)) {
      log().error("component '{}' did not appear within {} ms", c, discovery_timeout.count());
      event(c, ManagerEventKind::RESTORE_FAILED, "not found");
      return false;
    }
    State now = current_.count(c) ? current_[c] : tracker_->state(c);
    if (now == State::UNKNOWN) {
      // Not heard from yet (this manager was just started, perhaps respawned while
      // the components ran on): ask rather than assume it is unconfigured.
      try {
        now = state_clients_.at(c)->call({}, ms("service_timeout_s")).state;
      } catch (const dds::ServiceError&) {
        now = State::UNCONFIGURED;
      }
    }
    if (now == State::UNKNOWN) now = State::UNCONFIGURED;
    for (int attempt = 0; attempt < 2 && now != goal; ++attempt) {
      for (Transition t : component::path(now, goal)) {
        ChangeStateRequest req;
        req.transition = t;
        ChangeStateReply rep;
        bool late = false;
        try {
          rep = client.call(req, ms("service_timeout_s"));
        } catch (const dds::ServiceError& e) {
          // Slow is not failed: a configure that loads models on a busy machine can take
          // longer than one call's timeout. Wait for where it settles, then go on from there.
          const std::optional<State> settled =
              e.kind() == dds::ServiceError::Kind::timeout ? settled_state(c, discovery_timeout) : std::nullopt;
          if (!settled) {
            log().error("{} of '{}': {}", component::to_string(t), c, e.what());
            event(c, ManagerEventKind::RESTORE_FAILED, e.what());
            return false;
          }
          log().warn("{} of '{}' answered late; it is {}", component::to_string(t), c, component::to_string(*settled));
          current_[c] = now = *settled;
          late = true;
        } catch (const std::exception& e) {
          log().error("{} of '{}': {}", component::to_string(t), c, e.what());
          event(c, ManagerEventKind::RESTORE_FAILED, e.what());
          return false;
        }
        if (late) break;  // re-plan from the state it settled in
        current_[c] = now = rep.state;
        if (rep.outcome == "REJECTED") break;  // our idea of its state was stale: re-plan from the reply
        if (!rep.status.ok) {
          log().error("{} of '{}' {}: {}", component::to_string(t), c, rep.outcome, rep.status.message);
          event(c, ManagerEventKind::RESTORE_FAILED, rep.outcome + ": " + rep.status.message);
          return false;
        }
        event(c, ManagerEventKind::TRANSITIONED,
              std::string(component::to_string(t)) + " -> " + std::string(component::to_string(now)));
      }
    }
    return now == goal;
  }

  // The primary state `c` settles in (a transition in flight answers no other call
  // until it ends), asking until `deadline_in` runs out; nullopt if it never answers.
  std::optional<State> settled_state(const std::string& c, std::chrono::milliseconds deadline_in) {
    const auto deadline = std::chrono::steady_clock::now() + deadline_in;
    while (std::chrono::steady_clock::now() < deadline && !stop_) {
      try {
        const State s = state_clients_.at(c)->call({}, ms("service_timeout_s")).state;
        if (s == State::UNCONFIGURED || s == State::INACTIVE || s == State::ACTIVE || s == State::FINALIZED) return s;
      } catch (const dds::ServiceError&) {
      }
    }
    return std::nullopt;
  }

  SwapReply on_swap(const SwapRequest& req) {
    if (req.from == req.to) throw std::invalid_argument("swap needs two different components");
    auto done = std::make_shared<std::promise<std::string>>();
    auto result = done->get_future();
    enqueue([this, req, done] {
      if (std::find(managed_.begin(), managed_.end(), req.from) == managed_.end()) {
        done->set_value("'" + req.from + "' is not managed by this manager");
        return;
      }
      std::string error;
      if (std::find(managed_.begin(), managed_.end(), req.to) == managed_.end()) {
        // The new component takes the old one's place in the bring-up order.
        managed_.insert(std::find(managed_.begin(), managed_.end(), req.from) + 1, req.to);
        watch(req.to);
      }
      desired_[req.from] = State::INACTIVE;
      desired_[req.to] = State::ACTIVE;
      const auto wait = ms("service_timeout_s");
      if (current_.count(req.from) ? current_[req.from] == State::ACTIVE : true)
        if (!drive(req.from, State::INACTIVE, wait)) error = "could not deactivate '" + req.from + "'";
      if (error.empty() && !drive(req.to, State::ACTIVE, wait)) error = "could not activate '" + req.to + "'";
      if (error.empty()) {
        log().info("swapped '{}' for '{}'", req.from, req.to);
        event(req.to, ManagerEventKind::SWAPPED, "replaced " + req.from);
      }
      done->set_value(error);
    });
    if (result.wait_for(4 * ms("service_timeout_s")) != std::future_status::ready)
      throw std::runtime_error("swap timed out");
    const std::string error = result.get();
    if (!error.empty()) throw std::runtime_error(error);
    SwapReply rep;
    rep.status.ok = true;
    return rep;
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
      }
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
              if (drive(c, goal, ms("service_timeout_s")))
                event(c, ManagerEventKind::RESTORED, "back to " + std::string(component::to_string(goal)));
            });
            break;
          }
        }
      }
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

  std::vector<std::string> managed_;
  std::unique_ptr<LivelinessTracker> tracker_;
  std::map<std::string, std::unique_ptr<ChangeStateClient>> clients_;
  std::map<std::string, std::unique_ptr<GetStateClient>> state_clients_;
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
