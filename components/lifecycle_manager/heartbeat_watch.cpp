#include "components/lifecycle_manager/heartbeat_watch.hpp"

#include <spdlog/fmt/fmt.h>

namespace exg::lifecycle_manager {

HeartbeatWatch::HeartbeatWatch(dds::Participant& participant, std::string component, std::chrono::milliseconds timeout)
    : component_(std::move(component)),
      timeout_(timeout),
      heartbeats_(std::make_unique<dds::Reader<msg::Heartbeat>>(participant, "exg/heartbeat", dds::QosProfile::sensor,
                                                                 64)) {
  reset();
}

void HeartbeatWatch::poll() {
  for (const msg::Heartbeat& hb : heartbeats_->take()) {
    if (hb.component != component_) continue;
    if (incarnation_ != 0 && hb.incarnation != incarnation_) restarted_ = true;
    incarnation_ = hb.incarnation;
    last_ = std::chrono::steady_clock::now();
  }
}

void HeartbeatWatch::reset() {
  poll();
  restarted_ = false;
  // The incarnation is the next one heard: a process restored just now may answer a
  // service before its first heartbeat reaches us, and the one remembered is the dead one's.
  incarnation_ = 0;
  last_ = std::chrono::steady_clock::now();
}

bool HeartbeatWatch::lost() {
  poll();
  return restarted_ || std::chrono::steady_clock::now() - last_ > timeout_;
}

std::string HeartbeatWatch::why() const {
  if (restarted_) return component_ + " (process restarted)";
  return component_ + fmt::format(" (no heartbeat for {:.1f} s)", timeout_.count() / 1e3);
}

}  // namespace exg::lifecycle_manager
