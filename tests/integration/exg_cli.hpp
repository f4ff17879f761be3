// Runs the real `exg` binary for the integration tests.
#pragma once
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "runtime/launch/proc_file.hpp"
#include "tests/support/wait.hpp"

namespace exg::testing {

// `exg ARGS` with stderr merged into stdout: the exit code and the output. `env`
// (VAR=value ...) is added to this process's environment for it.
inline std::pair<int, std::string> run_exg(const std::string& args, const std::string& env = "") {
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + std::string(EXG_BIN_DIR) + "/exg " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// `exg ARGS...` in the background (output to `log` when given), stopped with SIGINT
// (an orderly shutdown) when destroyed unless stop() or wait() came first.
class Background {
 public:
  explicit Background(std::vector<std::string> args, const std::string& log = "")
      : Background(std::string(EXG_BIN_DIR) + "/exg", std::move(args), log) {}
  // Any program `exe` (a path) with `args`.
  Background(const std::string& exe, std::vector<std::string> args, const std::string& log) {
    args.insert(args.begin(), exe);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = getpid();
    // The log is emptied here, before this returns. The child used to truncate it after
    // fork, so a test waiting for a line in it could read the last round's lines first
    // (a round of --gtest_repeat writes the same file).
    const int log_fd = log.empty() ? -1 : open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (!log.empty() && log_fd < 0) std::fprintf(stderr, "Background: cannot write %s\n", log.c_str());
    pid_ = fork();
    if (pid_ != 0) {  // the test (or -1: no child)
      if (log_fd >= 0) close(log_fd);
      return;
    }
    // The child: only async-signal-safe calls from here to exec. It is stopped as stop()
    // would if the test dies first (a ctest timeout's SIGKILL): one left running answers
    // on the test's DDS domain and breaks the next test there. A test started from a
    // shell's background job inherits SIGINT ignored; the child must still hear stop()'s.
    signal(SIGINT, SIG_DFL);
    prctl(PR_SET_PDEATHSIG, SIGINT);
    if (getppid() != parent) _exit(127);
    if (log_fd >= 0) {
      dup2(log_fd, 1), dup2(log_fd, 2);  // the copies stay open across exec
      if (log_fd <= 2) fcntl(log_fd, F_SETFD, 0);  // dup2 onto itself leaves it close-on-exec
    }
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  ~Background() { stop(); }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  // SIGINT and wait; the wait status (-1 if it was not running).
  int stop() { return signal_and_wait(SIGINT); }
  int signal_and_wait(int sig) {
    if (pid_ > 0) kill(pid_, sig);
    return wait();
  }
  // Waits up to `limit` for it to end by itself: true and its wait status in `status`
  // if it did; false (still running) otherwise.
  bool wait_for(std::chrono::milliseconds limit, int& status) {
    if (pid_ <= 0) return false;
    const bool ended = eventually([&] { return waitpid(pid_, &status, WNOHANG) == pid_; }, limit);
    if (ended) pid_ = -1;
    return ended;
  }
  // Waits for it to end by itself; the wait status (-1 if it was not running).
  int wait() {
    if (pid_ <= 0) return -1;
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_ = -1;
};

// `exg launch FILE ARGS...` in the background.
class Launch : public Background {
 public:
  explicit Launch(const std::string& file, std::vector<std::string> args = {})
      : Background(with_launch(file, std::move(args))) {}

 private:
  static std::vector<std::string> with_launch(const std::string& file, std::vector<std::string> args) {
    args.insert(args.begin(), {"launch", file});
    return args;
  }
};

// The parent of process `pid` (0 if it is gone).
inline pid_t parent_of(pid_t pid) {
  const std::string all = exg::launch::read_proc_file(pid, "stat");
  const auto close = all.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0;
  char state = 0;
  int ppid = 0;
  std::sscanf(all.c_str() + close + 1, " %c %d", &state, &ppid);
  return ppid;
}

// A process under `root` (any depth) whose command line contains `part`; 0 if none.
inline pid_t find_descendant(pid_t root, const std::string& part) {
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = std::stoi(name);
    std::string line = exg::launch::read_proc_file(pid, "cmdline");
    for (auto& c : line)
      if (c == '\0') c = ' ';
    if (line.find(part) == std::string::npos) continue;
    for (pid_t p = parent_of(pid); p > 1; p = parent_of(p))
      if (p == root) return pid;
  }
  return 0;
}

}  // namespace exg::testing
