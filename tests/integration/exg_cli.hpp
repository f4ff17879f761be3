// Runs the real `exg` binary for the integration tests.
#pragma once
#include <chrono>
#include <csignal>
#include <cstdio>
#include <spawn.h>
#include <string>
#include <thread>
#include <utility>
#include <vector>
#include <sys/wait.h>

extern char** environ;

namespace exg::testing {

// `exg ARGS` with stderr merged into stdout: the exit code and the output.
inline std::pair<int, std::string> run_exg(const std::string& args) {
  const std::string cmd = std::string(EXG_BIN_DIR) + "/exg " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// True once `p()` holds, polling every 100 ms; false after `limit`.
template <class Pred>
bool eventually(Pred p, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!p()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return true;
}

// `exg launch FILE ARGS...` in the background, stopped with SIGINT (the launcher's
// orderly shutdown) when destroyed unless stop() came first.
class Launch {
 public:
  explicit Launch(const std::string& file, std::vector<std::string> args = {}) {
    const std::string exe = std::string(EXG_BIN_DIR) + "/exg";
    args.insert(args.begin(), {exe, "launch", file});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~Launch() { stop(); }
  Launch(const Launch&) = delete;
  Launch& operator=(const Launch&) = delete;

  bool started() const { return pid_ > 0; }
  // SIGINT and wait; the launcher's exit status (-1 if it was not running).
  int stop() {
    if (pid_ <= 0) return -1;
    int status = 0;
    kill(pid_, SIGINT);
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_ = -1;
};

}  // namespace exg::testing
