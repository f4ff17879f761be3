// Starts the processes of a launch description, respawns those that ask for it
// (backing off, and giving up on one that keeps dying: RespawnBackoff), and on SIGINT/SIGTERM shuts them down in reverse start order: SIGTERM, then
// SIGKILL for a process still running after the timeout.
#pragma once
#include <chrono>
#include <vector>

#include <sys/types.h>

#include "runtime/launch/launch_file.hpp"
#include "runtime/launch/respawn_backoff.hpp"

namespace exg::launch {

class Supervisor {
 public:
  explicit Supervisor(std::vector<ProcessSpec> processes,
                      std::chrono::milliseconds shutdown_timeout = std::chrono::seconds(5));

  // Blocks SIGINT/SIGTERM/SIGCHLD, starts every process, and supervises until a
  // signal arrives or every process has exited for good. Returns 0 on a signal-led
  // shutdown, else the first non-zero exit code seen (or 0).
  int run();

 private:
  struct Child {
    ProcessSpec spec;
    pid_t pid = -1;
    bool running = false;
    bool done = false;  // exited and will not respawn
    std::chrono::steady_clock::time_point respawn_at{};
    std::chrono::steady_clock::time_point started_at{};
    int starts = 0;
    RespawnBackoff backoff{RespawnLimits{}};
  };
  void start(Child& c);
  void reap(int& first_error);
  void shutdown();

  std::vector<Child> children_;
  std::chrono::milliseconds shutdown_timeout_;
};

}  // namespace exg::launch
