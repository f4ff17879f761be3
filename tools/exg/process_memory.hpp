// The resident memory of a process and everything under it, read from /proc: what
// exg eval --memory records after each episode, to show that no process of the
// system grows over a long run.
#pragma once
#include <sys/types.h>

#include <string>
#include <vector>

namespace exg::cli {

struct ProcessMemory {
  pid_t pid;
  std::string name;  // a container by its --name, anything else by its program
  long rss_kib;      // VmRSS
};

// `root` and its descendants; processes that end while being read are left out.
std::vector<ProcessMemory> tree_memory(pid_t root);

}  // namespace exg::cli
