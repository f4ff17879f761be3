// libFuzzer target: launch files. Any input either parses or fails with a
// LaunchError that starts with file:line:column; anything else (another exception,
// a crash, a sanitizer report) is a bug.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <string>

#include <unistd.h>

#include "runtime/launch/launch_file.hpp"

namespace {

const std::string& scratch_file() {
  static const std::string path = "/tmp/exg_launch_fuzz_" + std::to_string(getpid()) + ".yaml";
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    FILE* f = std::fopen(scratch_file().c_str(), "wb");
    if (!f) std::abort();
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  static const std::regex located("^[^\\n]*:[0-9]+:[0-9]+: ");
  try {
    exg::launch::parse_launch_file(scratch_file());
  } catch (const exg::launch::LaunchError& e) {
    if (!std::regex_search(e.what(), located)) {
      std::fprintf(stderr, "launch error without file:line:column: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}
