// Watches one component's heartbeat directly, beside the lifecycle manager's word
// (LossWatch): the component is lost when no heartbeat came for `timeout`, or when one
// comes from another incarnation of its process (it was restarted). exg eval watches
// the executive so: a manager respawned at the moment the executive dies may say so
// before eval's reader matches it. Polling, one thread.
#pragma once
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "exg/msg/types.hpp"
#include "runtime/dds/reader.hpp"

namespace exg::lifecycle_manager {

class HeartbeatWatch {
 public:
  HeartbeatWatch(dds::Participant& participant, std::string component, std::chrono::milliseconds timeout);

  // Starts afresh from the component as it is now.
  void reset();
  // Lost since the last reset: silent for the timeout, or restarted.
  bool lost();
  // Why lost() said so, as "executive (no heartbeat for 3.0 s)".
  std::string why() const;

 private:
  void poll();

  std::string component_;
  std::chrono::milliseconds timeout_;
  std::unique_ptr<dds::Reader<msg::Heartbeat>> heartbeats_;
  uint64_t incarnation_ = 0;  // 0: none heard since the reset
  bool restarted_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace exg::lifecycle_manager
