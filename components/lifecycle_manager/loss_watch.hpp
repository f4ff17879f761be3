// Follows a lifecycle manager's events (exg/<manager>/events) to know which of its
// components are lost right now: a component is lost from the manager's LOST event
// until its RESTORED event. Used by whoever calls managed components and must not
// wait out a timeout on one that died (the executive, exg eval). Polling, one thread.
// The events are kept for late joiners, so a watcher also hears what a just-respawned
// manager said before the watcher's reader matched it; events from before the watch
// began are history, not news, and are left out (this compares the manager's clock
// with ours: one host, or hosts whose clocks are synchronised).
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "exg/msg/types.hpp"
#include "runtime/dds/reader.hpp"

namespace exg::lifecycle_manager {

class LossWatch {
 public:
  // `ignore`: a component whose loss the watcher does not care about (usually itself).
  LossWatch(dds::Participant& participant, const std::string& manager = "lifecycle_manager",
            const std::string& ignore = "");

  // Reads the events that came since the last poll.
  void poll();

  // LOST events seen so far: a caller notes the count when it starts and knows a
  // component was lost since when it grows.
  uint64_t losses() {
    poll();
    return losses_;
  }
  // The same for one component (a loss and its restore may come in one poll).
  uint64_t losses(const std::string& component) {
    poll();
    const auto it = losses_of_.find(component);
    return it == losses_of_.end() ? 0 : it->second;
  }
  // The components lost now, with what the manager said about each.
  const std::map<std::string, std::string>& lost() {
    poll();
    return lost_;
  }
  // "sim (no heartbeat), motion (process restarted)"; empty when none is lost.
  std::string describe_lost();
  // The last component reported lost, as "sim (no heartbeat)".
  const std::string& last_loss() const { return last_loss_; }
  // What the manager said when it last reported `component` lost.
  std::string last_loss(const std::string& component) const {
    const auto it = last_detail_.find(component);
    return component + " (" + (it == last_detail_.end() ? "not reported lost" : it->second) + ")";
  }

  // Waits until no component is lost. False when `timeout` passes first, or when
  // the manager gave up restoring one (RESTORE_FAILED: waiting longer is pointless).
  bool wait_restored(std::chrono::milliseconds timeout);

 private:
  std::string ignore_;
  msg::Time since_;
  std::unique_ptr<dds::Reader<msg::ManagerEvent>> events_;
  uint64_t losses_ = 0;
  std::map<std::string, uint64_t> losses_of_;
  std::map<std::string, std::string> last_detail_;
  std::string last_loss_;
  std::map<std::string, std::string> lost_;
  std::map<std::string, std::string> given_up_;  // subset of lost_ the manager no longer restores
};

}  // namespace exg::lifecycle_manager
