// Foxglove's own readers on a recording: `node tests/js/check_mcap.mjs FILE` (its
// @mcap/core reads every record and checks CRCs and the summary, its
// @foxglove/omgidl-serialization decodes every message), and its report as JSON.
#pragma once
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace exg::testing {

inline nlohmann::json foxglove_report(const std::string& file) {
  const std::string js = std::string(EXG_SOURCE_DIR) + "/tests/js";
  if (!std::filesystem::exists(js + "/node_modules/@mcap/core"))
    throw std::runtime_error("Foxglove's readers are not installed in " + js + ": run scripts/install-deps.sh");
  const std::string cmd = "node " + js + "/check_mcap.mjs '" + file + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  pclose(p);
  try {
    return nlohmann::json::parse(out);
  } catch (const nlohmann::json::exception&) {
    throw std::runtime_error("check_mcap.mjs did not answer with JSON:\n" + out);
  }
}

}  // namespace exg::testing
