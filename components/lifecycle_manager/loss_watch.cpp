#include "components/lifecycle_manager/loss_watch.hpp"

#include <thread>
#include <tuple>

#include "runtime/component/component.hpp"

namespace exg::lifecycle_manager {

using msg::ManagerEventKind;

LossWatch::LossWatch(dds::Participant& pp, const std::string& manager, const std::string& ignore)
    : ignore_(ignore),
      since_(component::now_msg_time()),
      events_(std::make_unique<dds::Reader<msg::ManagerEvent>>(pp, "exg/" + manager + "/events",
                                                                dds::QosProfile::state, 256)) {}

void LossWatch::poll() {
  for (const auto& e : events_->take()) {
    if (e.component == ignore_) continue;
    if (std::tie(e.stamp.sec, e.stamp.nanosec) < std::tie(since_.sec, since_.nanosec)) continue;
    switch (e.kind) {
      case ManagerEventKind::LOST:
        ++losses_;
        ++losses_of_[e.component];
        last_detail_[e.component] = e.detail;
        lost_[e.component] = e.detail;
        last_loss_ = e.component + " (" + e.detail + ")";
        given_up_.erase(e.component);
        break;
      case ManagerEventKind::RESTORED:
        lost_.erase(e.component);
        given_up_.erase(e.component);
        break;
      case ManagerEventKind::RESTORE_FAILED:
        if (lost_.count(e.component)) given_up_[e.component] = e.detail;
        break;
      default:
        break;
    }
  }
}

std::string LossWatch::describe_lost() {
  std::string out;
  for (const auto& [c, why] : lost()) out += (out.empty() ? "" : ", ") + c + " (" + why + ")";
  return out;
}

bool LossWatch::wait_restored(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!lost().empty()) {
    if (!given_up_.empty() || std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

}  // namespace exg::lifecycle_manager
