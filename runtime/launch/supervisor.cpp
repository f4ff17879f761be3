#include "runtime/launch/supervisor.hpp"

#include <csignal>
#include <cstring>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

namespace exg::launch {

using Clock = std::chrono::steady_clock;

namespace {

sigset_t supervised_signals() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGTERM);
  sigaddset(&s, SIGCHLD);
  return s;
}

std::chrono::milliseconds ms(double seconds) { return std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000)); }

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by ") + strsignal(WTERMSIG(status));
  return "stopped";
}

}  // namespace

Supervisor::Supervisor(std::vector<ProcessSpec> processes, std::chrono::milliseconds shutdown_timeout)
    : shutdown_timeout_(shutdown_timeout) {
  for (auto& p : processes) {
    const RespawnLimits limits{ms(p.respawn_delay_s), ms(p.respawn_max_delay_s), p.respawn_max_failures,
                               ms(p.respawn_window_s)};
    children_.push_back(Child{std::move(p)});
    children_.back().backoff = RespawnBackoff(limits);
  }
}

void Supervisor::start(Child& c) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    spdlog::error("[launch] cannot start {}: {}", c.spec.name, strerror(errno));
    c.done = true;
    return;
  }
  if (pid == 0) {
    // Own process group: a terminal's Ctrl-C reaches only the launcher, which then
    // shuts the processes down in order. Die with the launcher if it is killed.
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    for (const auto& [k, v] : c.spec.env) setenv(k.c_str(), v.c_str(), 1);
    std::vector<char*> argv;
    for (auto& a : c.spec.argv) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    fprintf(stderr, "[launch] cannot run %s: %s\n", argv[0], strerror(errno));
    _exit(127);
  }
  c.pid = pid;
  c.running = true;
  c.started_at = Clock::now();
  ++c.starts;
  spdlog::info("[launch] started {} (pid {})", c.spec.name, pid);
}

void Supervisor::reap(int& first_error) {
  while (true) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid <= 0) return;
    for (auto& c : children_) {
      if (c.pid != pid || !c.running) continue;
      c.running = false;
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 1;  // what run() returns for it
      const bool failed = code != 0;
      const auto ran = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - c.started_at);
      const auto wait = c.spec.respawn ? c.backoff.on_exit(ran) : std::nullopt;
      if (wait) {
        c.respawn_at = Clock::now() + *wait;
        spdlog::warn("[launch] {} (pid {}) {} after {:.1f} s; respawning in {:.1f} s", c.spec.name, pid,
                     describe_status(status), ran.count() / 1e3, wait->count() / 1e3);
      } else if (c.spec.respawn) {
        c.done = true;
        if (first_error == 0) first_error = failed ? code : 1;  // given up on: an error even if it exited 0
        spdlog::error("[launch] {} (pid {}) {}; it died {} times in a row within {:.1f} s of starting: not respawning "
                      "it again (respawn_max_failures)",
                      c.spec.name, pid, describe_status(status), c.backoff.failures(),
                      c.backoff.limits().window.count() / 1e3);
      } else {
        c.done = true;
        if (failed && first_error == 0) first_error = code;
        spdlog::log(failed ? spdlog::level::warn : spdlog::level::info, "[launch] {} (pid {}) {}", c.spec.name, pid,
                    describe_status(status));
      }
    }
  }
}

int Supervisor::run() {
  const sigset_t signals = supervised_signals();
  sigset_t old;
  sigprocmask(SIG_BLOCK, &signals, &old);
  for (auto& c : children_) start(c);
  int first_error = 0;
  while (true) {
    reap(first_error);
    bool all_done = true;
    const auto now = Clock::now();
    for (auto& c : children_) {
      if (!c.running && !c.done && now >= c.respawn_at) start(c);
      all_done = all_done && c.done;
    }
    if (all_done) break;
    timespec tick{0, 100 * 1000 * 1000};
    const int sig = sigtimedwait(&signals, nullptr, &tick);
    if (sig == SIGINT || sig == SIGTERM) {
      spdlog::info("[launch] {} received, shutting down", sig == SIGINT ? "SIGINT" : "SIGTERM");
      shutdown();
      sigprocmask(SIG_SETMASK, &old, nullptr);
      return 0;
    }
  }
  sigprocmask(SIG_SETMASK, &old, nullptr);
  return first_error;
}

void Supervisor::shutdown() {
  for (auto it = children_.rbegin(); it != children_.rend(); ++it) {
    Child& c = *it;
    c.spec.respawn = false;
    if (!c.running) continue;
    kill(c.pid, SIGTERM);
    const auto deadline = Clock::now() + shutdown_timeout_;
    int status = 0;
    while (waitpid(c.pid, &status, WNOHANG) == 0) {
      if (Clock::now() >= deadline) {
        spdlog::warn("[launch] {} (pid {}) still running after {} ms; sending SIGKILL", c.spec.name, c.pid,
                     shutdown_timeout_.count());
        kill(c.pid, SIGKILL);
        waitpid(c.pid, &status, 0);
        break;
      }
      usleep(10 * 1000);
    }
    c.running = false;
    spdlog::info("[launch] {} {}", c.spec.name, describe_status(status));
  }
}

}  // namespace exg::launch
