// exg_container: hosts components in one process. Loads the components given on
// the command line, then serves load/unload/list until SIGINT or SIGTERM, when it
// shuts its components down in reverse order. SIGUSR1 logs the heap's figures
// (`kill -USR1 <pid>`): what is in use against what the process holds, which tells a
// leak from memory that is free but not yet given back.
#include <csignal>
#include <cstdlib>
#include <malloc.h>
#include <fstream>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "runtime/container/container.hpp"

namespace {

void log_heap(const std::string& name) {
  const struct mallinfo2 m = mallinfo2();
  const auto kib = [](size_t bytes) { return bytes / 1024; };
  spdlog::info("[{}] heap: {} KiB in use, {} KiB free in the arenas, {} KiB in {} mmapped blocks", name,
               kib(m.uordblks + m.hblkhd), kib(m.fordblks), kib(m.hblkhd), m.hblks);
}

// EXG_MALLOC_MMAP_THRESHOLD: unset, 128 KiB (glibc's default, fixed); "adaptive",
// glibc's rising threshold; or bytes. False, with the reason, for anything else.
// mallopt's own answer is not checked: under ASan, whose allocator has no such
// setting, it refuses every call, and the process runs as well without.
bool set_mmap_threshold(const char* value) {
  if (!value || !*value) {
    mallopt(M_MMAP_THRESHOLD, 128 * 1024);
    return true;
  }
  if (std::string(value) == "adaptive") return true;
  char* end = nullptr;
  const long long bytes = std::strtoll(value, &end, 10);
  constexpr long long kMax = 32ll << 20;  // glibc's limit on 64-bit
  if (*end != 0 || bytes < 0 || bytes > kMax) {
    std::cerr << "exg_container: EXG_MALLOC_MMAP_THRESHOLD='" << value
              << "': expected 'adaptive' or a number of bytes from 0 to " << kMax << "\n";
    return false;
  }
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(bytes));
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"exg_container: hosts exgrasp components (plugins) in one process"};
  std::string name = "container";
  std::string spec_yaml, spec_file;
  std::vector<std::string> types;
  app.add_option("-n,--name", name, "container name; services are exg/<name>/load_component etc.")
      ->capture_default_str();
  app.add_option("--spec", spec_yaml, "YAML list of components to load: [{type, name, namespace, params, remaps, state}]");
  app.add_option("--spec-file", spec_file, "file with such a YAML list")->check(CLI::ExistingFile);
  app.add_option("-c,--component", types, "component type to load with default name and parameters (repeatable)");
  CLI11_PARSE(app, argc, argv);

  // Handle SIGINT/SIGTERM synchronously on this thread; block them before any thread starts.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  // Large blocks (clouds, a rollout's MjData) are mapped and unmapped with each
  // allocation, at glibc's default threshold. glibc would otherwise raise the threshold
  // to the largest block freed so far, and serve the next clouds from the heap, where
  // the long-lived small allocations between them keep the pages from going back.
  // That costs a page fault per 4 KiB of every large sample received (Cyclone's
  // receive buffers and its copy of each sample are fresh blocks): about 4.5 ms of CPU
  // per fused cloud, most of receiving one. A process that takes clouds at a high rate
  // sets EXG_MALLOC_MMAP_THRESHOLD=adaptive (glibc's own behaviour: freed large blocks
  // are reused, 0.4 ms per cloud) or a size in bytes; bringup/sim.yaml's perception does.
  if (!set_mmap_threshold(std::getenv("EXG_MALLOC_MMAP_THRESHOLD"))) return 2;

  try {
    std::vector<exg::container::ComponentSpec> specs;
    if (!spec_file.empty()) specs = exg::container::parse_specs(YAML::LoadFile(spec_file));
    if (!spec_yaml.empty()) {
      auto more = exg::container::parse_specs(YAML::Load(spec_yaml));
      specs.insert(specs.end(), more.begin(), more.end());
    }
    for (const auto& t : types) specs.push_back(exg::container::ComponentSpec{t, "", "", {}, {}, {}});

    exg::container::Container container(name);
    for (const auto& s : specs) container.load(s);
    spdlog::info("[{}] ready with {} component(s)", name, container.list().size());

    // Until SIGINT/SIGTERM; every few seconds the heap's free pages go back to the
    // system. glibc keeps what a large request once needed (a big cloud, many grasp
    // candidates) in its arenas, and the RSS of a long-running container would show
    // that high-water mark rather than what it holds.
    int sig = -1;
    const timespec every{5, 0};
    while (sig < 0 || sig == SIGUSR1) {
      if (sig == SIGUSR1) log_heap(name);
      sig = sigtimedwait(&signals, nullptr, &every);
      if (sig < 0) malloc_trim(0);
    }
    spdlog::info("[{}] {} received, shutting down", name, sig == SIGINT ? "SIGINT" : "SIGTERM");
    container.shutdown_all();
  } catch (const std::exception& e) {
    spdlog::critical("[{}] {}", name, e.what());
    return 1;
  }
  return 0;
}
