// exg view: the Foxglove bridge against the current domain, in the foreground, until
// Ctrl-C. It is the foxglove_bridge component in an exg_container of its own, so
// `exg view` and a launch file's bridge are the same program.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runtime/dds/participant.hpp"
#include "tools/exg/cli_common.hpp"

namespace exg::cli {

namespace {

struct ViewOptions {
  int port = 8765;
  std::string address = "127.0.0.1";
  int queue_depth = 8;
  std::vector<std::string> topics;
};

[[noreturn]] void view(const ViewOptions& o) {
  // The spec is YAML; JSON is YAML, and nlohmann quotes whatever the user typed.
  const nlohmann::json params{{"port", o.port}, {"address", o.address}, {"queue_depth", o.queue_depth},
                              {"topics", o.topics}};
  const nlohmann::json spec = nlohmann::json::array(
      {{{"type", "foxglove_bridge::FoxgloveBridge"}, {"name", "foxglove_bridge"}, {"params", params}, {"state", "active"}}});
  const auto container = std::filesystem::read_symlink("/proc/self/exe").parent_path() / "exg_container";
  std::vector<std::string> args{"exg_container", "--name", "foxglove_bridge_container", "--spec", spec.dump()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Under EXG_SECURITY the viewer is the command line's: it joins as this process would.
  setenv("EXG_ENCLAVE", dds::enclave_for("exg/cli").c_str(), 1);
  execv(container.c_str(), argv.data());
  throw CliError("cannot run " + container.string() + ": " + std::strerror(errno));
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  auto* v = app.add_subcommand(
      "view",
      "serve the running system to Foxglove (Open connection > Foxglove WebSocket > ws://localhost:8765): every topic "
      "with its IDL schema, and foxglove/points, foxglove/completed, foxglove/scene, foxglove/tf for the 3-D panel");
  v->add_option("--port", o->port, "TCP port (0: any free one, logged)")->capture_default_str()->check(CLI::Range(0, 65535));
  v->add_option("--address", o->address, "address to listen on (0.0.0.0 for other machines)")->capture_default_str();
  v->add_option("--queue-depth", o->queue_depth, "messages kept per subscription for a slow client; older ones are dropped")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  v->add_option("--topics", o->topics, "only these DDS topics (default: every one)");
  v->callback([o] { view(*o); });
}

}  // namespace exg::cli
