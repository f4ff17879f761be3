#include "tools/exg/process_memory.hpp"

#include <filesystem>
#include <sstream>

#include "runtime/launch/proc_file.hpp"

namespace exg::cli {

namespace {

std::string name_of(pid_t pid) {
  std::string cmd = launch::read_proc_file(pid, "cmdline");
  std::vector<std::string> argv;
  std::istringstream parts(cmd);
  for (std::string a; std::getline(parts, a, '\0');) argv.push_back(a);
  for (std::size_t i = 0; i + 1 < argv.size(); ++i)
    if (argv[i] == "--name") return argv[i + 1];
  if (argv.empty()) return "?";
  std::string name = std::filesystem::path(argv[0]).filename();
  if (name == "exg" && argv.size() > 1) name += " " + argv[1];
  return name;
}

long rss_kib(pid_t pid) {
  std::istringstream status(launch::read_proc_file(pid, "status"));
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

void collect(pid_t pid, std::vector<ProcessMemory>& out) {
  const long rss = rss_kib(pid);
  if (rss < 0) return;  // gone
  out.push_back({pid, name_of(pid), rss});
  // Not a range-for: its increment throws if the process ends mid-listing.
  std::error_code ec;
  for (std::filesystem::directory_iterator task("/proc/" + std::to_string(pid) + "/task", ec), end; !ec && task != end;
       task.increment(ec)) {
    std::istringstream children(
        launch::read_proc_file(pid, "task/" + task->path().filename().string() + "/children"));
    for (pid_t child; children >> child;) collect(child, out);
  }
}

}  // namespace

std::vector<ProcessMemory> tree_memory(pid_t root) {
  std::vector<ProcessMemory> out;
  collect(root, out);
  return out;
}

}  // namespace exg::cli
