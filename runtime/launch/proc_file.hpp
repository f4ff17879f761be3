// Reading a process's files under /proc while the process may be ending.
//
// A process can exit between opening /proc/PID/FILE and reading it; the read then
// fails with ESRCH, and an std::ifstream read through istreambuf_iterator throws
// for that ("basic_filebuf::underflow error reading the file: No such process")
// instead of ending. Anything that scans other processes reads through these.
#pragma once
#include <fcntl.h>
#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <string>

namespace exg::launch {

// What can be read from the open file `fd` until its end or an error (a process
// that is gone reads as what was read before it went, usually nothing).
inline std::string read_until_error(int fd) {
  std::string text;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      text.append(buffer, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      return text;
    }
  }
}

// The text of /proc/`pid`/`file` ("cmdline", "stat", "status", "task/T/children");
// empty if the process is gone.
inline std::string read_proc_file(pid_t pid, const std::string& file) {
  const std::string path = "/proc/" + std::to_string(pid) + "/" + file;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return {};
  std::string text = read_until_error(fd);
  ::close(fd);
  return text;
}

}  // namespace exg::launch
