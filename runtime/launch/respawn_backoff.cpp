#include "runtime/launch/respawn_backoff.hpp"

#include <algorithm>

namespace exg::launch {

std::optional<std::chrono::milliseconds> RespawnBackoff::on_exit(std::chrono::milliseconds ran) {
  if (ran >= limits_.window) failures_ = 0;
  ++failures_;
  if (failures_ >= limits_.max_failures) return std::nullopt;
  // delay · 2^(failures-1), doubled step by step so that it cannot overflow.
  std::chrono::milliseconds wait = limits_.delay;
  for (int i = 1; i < failures_ && wait < limits_.max_delay; ++i) wait *= 2;
  return std::min(wait, std::max(limits_.max_delay, limits_.delay));
}

}  // namespace exg::launch
