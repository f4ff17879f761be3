#include "runtime/launch/check.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <regex>
#include <unistd.h>

#include "runtime/component/registry.hpp"
#include "runtime/container/plugin_loader.hpp"

namespace exg::launch {

namespace fs = std::filesystem;

namespace {

// A remap's names as Component::resolve takes them: relative or absolute topic names.
bool valid_topic_name(const std::string& n) {
  static const std::regex re(R"(/?[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*)");
  return std::regex_match(n, re);
}

bool on_path(const std::string& cmd) {
  if (cmd.find('/') != std::string::npos) return access(cmd.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path candidate = fs::path(dirs.substr(start, end - start)) / cmd;
    if (access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) return true;
    start = end + 1;
  }
  return false;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// Where `param` of `spec` was set, else where the component was declared.
std::string origin_of(const container::ComponentSpec& spec, const std::string& param) {
  auto it = spec.param_origins.find(param);
  return it != spec.param_origins.end() ? it->second : spec.origin;
}

void check_component(const container::ComponentSpec& spec, const std::shared_ptr<dds::Participant>& participant,
                     std::vector<std::string>& problems) {
  try {
    container::load_plugin_for(spec.type);
  } catch (const std::exception& e) {
    problems.push_back(spec.origin + ": " + e.what());
    return;
  }
  const component::ComponentOptions options = container::options_for(spec, participant);
  std::unique_ptr<component::Component> c;
  try {
    c = (*component::ComponentRegistry::instance().find(spec.type))(options);
  } catch (const std::exception& e) {
    problems.push_back(spec.origin + ": " + spec.type + " cannot be constructed: " + e.what());
    return;
  }
  const component::Parameters& params = c->params();
  if (spec.params && spec.params.IsMap()) {
    for (const auto& kv : spec.params) {
      const std::string name = kv.first.Scalar();
      if (!params.has(name)) {
        problems.push_back(origin_of(spec, name) + ": " + spec.type + " has no parameter '" + name +
                           "' (it has: " + join(params.names()) + ")");
        continue;
      }
      try {
        component::parse_param(params.decl(name), kv.second);
      } catch (const component::ParamError& e) {
        problems.push_back(origin_of(spec, name) + ": " + e.what());
      }
    }
  }
  for (const auto& [from, to] : spec.remaps)
    if (!valid_topic_name(from) || !valid_topic_name(to))
      problems.push_back(spec.origin + ": remap '" + from + "' -> '" + to +
                         "': a topic name is letters, digits and '_' in parts split by '/'");
}

}  // namespace

std::vector<std::string> check_launch(const LaunchDescription& d) {
  std::vector<std::string> problems;
  std::shared_ptr<dds::Participant> participant;  // made only if there is a component to construct
  std::map<std::string, std::string> declared;    // full component name -> where
  for (const auto& p : d.processes) {
    if (p.components.empty() && !p.argv.empty() && !on_path(p.argv[0]))
      problems.push_back(p.origin + ": cmd '" + p.argv[0] + "' is not an executable on PATH");
    for (const auto& spec : p.components) {
      const std::string full =
          component::full_name(spec.ns, spec.name.empty() ? container::default_name(spec.type) : spec.name);
      if (auto [it, fresh] = declared.emplace(full, spec.origin); !fresh)
        problems.push_back(spec.origin + ": a component named '" + full + "' is declared already (" + it->second +
                           "); `exg lifecycle` would reach only one of them");
      if (!participant) participant = std::make_shared<dds::Participant>("exg/launch_check");
      check_component(spec, participant, problems);
    }
  }
  return problems;
}

}  // namespace exg::launch
