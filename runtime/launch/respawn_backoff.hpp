// When to start a process again after it exits, in the manner of systemd's
// StartLimitBurst and Kubernetes' crash-loop back-off: a process that dies soon after
// it started is waited for longer each time (doubling from the base delay, capped),
// and after `max_failures` such deaths in a row it is given up on. A process that
// ran for `window` before it exited counts as having started well: the next wait is
// the base delay again. No clocks are read in here, so the policy is tested alone.
#pragma once
#include <chrono>
#include <optional>

namespace exg::launch {

struct RespawnLimits {
  std::chrono::milliseconds delay{1000};      // wait after the first exit
  std::chrono::milliseconds max_delay{30000};  // the doubling stops here
  int max_failures = 5;                        // exits in a row, each after a short run, that end it
  std::chrono::milliseconds window{10000};     // a run this long resets the count
};

class RespawnBackoff {
 public:
  explicit RespawnBackoff(RespawnLimits limits) : limits_(limits) {}

  // A process that ran for `ran` exited: how long to wait before starting it again,
  // or nullopt to give up.
  std::optional<std::chrono::milliseconds> on_exit(std::chrono::milliseconds ran);

  int failures() const { return failures_; }  // short runs in a row so far
  const RespawnLimits& limits() const { return limits_; }

 private:
  RespawnLimits limits_;
  int failures_ = 0;
};

}  // namespace exg::launch
