// Tracks which components are alive from their heartbeats; no DDS, no threads.
// A component is lost when no heartbeat came for `timeout`; a heartbeat with a new
// incarnation means the process was restarted (respawned), whether or not the loss
// was noticed first.
#pragma once
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "runtime/component/lifecycle.hpp"

namespace exg::lifecycle_manager {

using Clock = std::chrono::steady_clock;

enum class LivelinessEvent { lost, returned, respawned };

struct LivelinessChange {
  std::string component;
  LivelinessEvent event;
  component::State state;  // reported by the heartbeat (lost: the last one known)
};

class LivelinessTracker {
 public:
  explicit LivelinessTracker(std::chrono::milliseconds timeout) : timeout_(timeout) {}

  void watch(const std::string& component);
  void unwatch(const std::string& component) { entries_.erase(component); }
  bool watched(const std::string& component) const { return entries_.count(component) != 0; }

  // A heartbeat arrived at `now`. Heartbeats of unwatched components are ignored.
  std::vector<LivelinessChange> on_heartbeat(const std::string& component, uint64_t incarnation, component::State state,
                                             Clock::time_point now);
  // Reports components whose heartbeat stopped (once per loss).
  std::vector<LivelinessChange> check(Clock::time_point now);

  bool alive(const std::string& component) const;
  bool ever_seen(const std::string& component) const;
  // The process incarnation its heartbeats last came from; 0 before the first.
  uint64_t incarnation(const std::string& component) const {
    const auto it = entries_.find(component);
    return it == entries_.end() ? 0 : it->second.incarnation;
  }
  // Last reported state; UNKNOWN before the first heartbeat.
  component::State state(const std::string& component) const;

 private:
  struct Entry {
    bool seen = false;
    bool alive = false;
    uint64_t incarnation = 0;
    component::State state = component::State::UNKNOWN;
    Clock::time_point last{};
  };
  std::chrono::milliseconds timeout_;
  std::map<std::string, Entry> entries_;
};

}  // namespace exg::lifecycle_manager
