#include "components/lifecycle_manager/liveliness.hpp"

namespace exg::lifecycle_manager {

void LivelinessTracker::watch(const std::string& component) { entries_.try_emplace(component); }

std::vector<LivelinessChange> LivelinessTracker::on_heartbeat(const std::string& component, uint64_t incarnation,
                                                              component::State state, Clock::time_point now) {
  std::vector<LivelinessChange> out;
  auto it = entries_.find(component);
  if (it == entries_.end()) return out;
  Entry& e = it->second;
  if (e.seen && incarnation != e.incarnation) out.push_back({component, LivelinessEvent::respawned, state});
  else if (e.seen && !e.alive) out.push_back({component, LivelinessEvent::returned, state});
  e.seen = e.alive = true;
  e.incarnation = incarnation;
  e.state = state;
  e.last = now;
  return out;
}

std::vector<LivelinessChange> LivelinessTracker::check(Clock::time_point now) {
  std::vector<LivelinessChange> out;
  for (auto& [name, e] : entries_) {
    if (e.alive && now - e.last > timeout_) {
      e.alive = false;
      out.push_back({name, LivelinessEvent::lost, e.state});
    }
  }
  return out;
}

bool LivelinessTracker::alive(const std::string& component) const {
  auto it = entries_.find(component);
  return it != entries_.end() && it->second.alive;
}

bool LivelinessTracker::ever_seen(const std::string& component) const {
  auto it = entries_.find(component);
  return it != entries_.end() && it->second.seen;
}

component::State LivelinessTracker::state(const std::string& component) const {
  auto it = entries_.find(component);
  return it == entries_.end() ? component::State::UNKNOWN : it->second.state;
}

}  // namespace exg::lifecycle_manager
