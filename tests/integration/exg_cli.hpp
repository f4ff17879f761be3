// Runs the real `exg` binary for the integration tests.
#pragma once
#include <cstdio>
#include <string>
#include <utility>
#include <sys/wait.h>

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

}  // namespace exg::testing
