// Where a test process writes its files (results, logs, recordings, keys): one
// directory of its own under the system's temp directory, named after the test
// program and its pid, removed once every test has run if all of them passed. After a
// failure it stays, and its path is printed, since its logs are what to read then.
#pragma once
#include <errno.h>  // program_invocation_short_name
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

namespace exg::testing {

namespace detail {

inline const std::filesystem::path& scratch_dir() {
  struct Cleanup : ::testing::Environment {
    std::filesystem::path dir;
    void TearDown() override {
      if (::testing::UnitTest::GetInstance()->Passed()) {
        std::error_code ignored;
        std::filesystem::remove_all(dir, ignored);
      } else {
        std::fprintf(stderr, "this test's files are kept in %s\n", dir.c_str());
      }
    }
  };
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() /
             (std::string(program_invocation_short_name) + "_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    // gtest owns and deletes the environment; it tears down after the last test.
    auto* cleanup = new Cleanup;
    cleanup->dir = d;
    ::testing::AddGlobalTestEnvironment(cleanup);
    return d;
  }();
  return dir;
}

}  // namespace detail

// The path of `name` in this test process's own scratch directory. The directory is
// made again if an earlier round of --gtest_repeat passed and removed it.
inline std::string scratch(const std::string& name) {
  std::filesystem::create_directories(detail::scratch_dir());
  return (detail::scratch_dir() / name).string();
}

}  // namespace exg::testing
