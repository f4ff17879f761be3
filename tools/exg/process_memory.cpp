#include "tools/exg/process_memory.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace exg::cli {

namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  return {(std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()};
}

std::string name_of(pid_t pid) {
  std::string cmd = read_all("/proc/" + std::to_string(pid) + "/cmdline");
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
  std::istringstream status(read_all("/proc/" + std::to_string(pid) + "/status"));
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

void collect(pid_t pid, std::vector<ProcessMemory>& out) {
  const long rss = rss_kib(pid);
  if (rss < 0) return;  // gone
  out.push_back({pid, name_of(pid), rss});
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    std::istringstream children(read_all(task.path() / "children"));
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
