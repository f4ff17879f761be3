// Foxglove's own readers on a recording: `node tests/js/check_mcap.mjs FILE` (its
// @mcap/core reads every record and checks CRCs and the summary, its
// @foxglove/omgidl-serialization decodes every message), and its report as JSON; and
// Foxglove's own client on a bridge: `node tests/js/check_bridge.mjs URL ...`.
#pragma once
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace exg::testing {

// `node [NODE_FLAGS] tests/js/SCRIPT ARGS`, its output parsed as JSON.
inline nlohmann::json run_foxglove_js(const std::string& node_flags, const std::string& script, const std::string& args) {
  const std::string js = std::string(EXG_SOURCE_DIR) + "/tests/js";
  if (!std::filesystem::exists(js + "/node_modules/@mcap/core"))
    throw std::runtime_error("Foxglove's readers are not installed in " + js + ": run scripts/install-deps.sh");
  const std::string cmd = "node " + node_flags + " " + js + "/" + script + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  pclose(p);
  try {
    return nlohmann::json::parse(out);
  } catch (const nlohmann::json::exception&) {
    throw std::runtime_error(script + " did not answer with JSON:\n" + out);
  }
}

inline nlohmann::json foxglove_report(const std::string& file) { return run_foxglove_js("", "check_mcap.mjs", "'" + file + "'"); }

// Foxglove's ws-protocol client on the bridge at `url` (Node 20's WebSocket is behind a flag).
inline nlohmann::json foxglove_client(const std::string& url, const std::string& args) {
  return run_foxglove_js("--experimental-websocket", "check_bridge.mjs", url + " " + args);
}

}  // namespace exg::testing
