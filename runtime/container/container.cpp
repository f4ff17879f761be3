#include "runtime/container/container.hpp"

#include <algorithm>
#include <cctype>

#include <spdlog/spdlog.h>

#include "runtime/component/registry.hpp"
#include "runtime/container/plugin_loader.hpp"

namespace exg::container {

using namespace exg::msg;
using component::State;

std::string default_name(const std::string& type) {
  const auto sep = type.rfind("::");
  std::string n = sep == std::string::npos ? type : type.substr(sep + 2);
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
  return n;
}

namespace {

[[noreturn]] void spec_error(const YAML::Node& n, const std::string& what) {
  const auto m = n.Mark();
  throw std::runtime_error("line " + std::to_string(m.line + 1) + ", column " + std::to_string(m.column + 1) +
                           ": " + what);
}

}  // namespace

std::vector<ComponentSpec> parse_specs(const YAML::Node& list) {
  std::vector<ComponentSpec> specs;
  if (!list || list.IsNull()) return specs;
  if (!list.IsSequence()) spec_error(list, "expected a list of components");
  for (const auto& n : list) {
    if (!n.IsMap()) spec_error(n, "expected a component map with type, name, namespace, params, remaps, state");
    ComponentSpec s;
    for (const auto& kv : n) {
      const auto key = kv.first.as<std::string>();
      if (key == "type") s.type = kv.second.as<std::string>();
      else if (key == "name") s.name = kv.second.as<std::string>();
      else if (key == "namespace") s.ns = kv.second.as<std::string>();
      else if (key == "params") s.params = kv.second;
      else if (key == "remaps") {
        if (!kv.second.IsMap()) spec_error(kv.second, "remaps must be a map of from: to");
        for (const auto& r : kv.second) s.remaps[r.first.as<std::string>()] = r.second.as<std::string>();
      } else if (key == "origin") {
        s.origin = kv.second.as<std::string>();
      } else if (key == "param_origins") {
        if (!kv.second.IsMap()) spec_error(kv.second, "param_origins must be a map of parameter: file:line:column");
        for (const auto& r : kv.second) s.param_origins[r.first.as<std::string>()] = r.second.as<std::string>();
      } else if (key == "state") {
        const auto st = component::state_from_string(kv.second.as<std::string>());
        if (!st || (*st != State::UNCONFIGURED && *st != State::INACTIVE && *st != State::ACTIVE))
          spec_error(kv.second, "state must be one of: unconfigured, inactive, active");
        s.initial_state = *st;
      } else {
        spec_error(kv.first, "unknown key '" + key + "' (expected type, name, namespace, params, remaps, state)");
      }
    }
    if (s.type.empty()) spec_error(n, "a component needs a type");
    specs.push_back(std::move(s));
  }
  return specs;
}

YAML::Node specs_to_yaml(const std::vector<ComponentSpec>& specs) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const auto& s : specs) {
    YAML::Node n;
    n["type"] = s.type;
    if (!s.name.empty()) n["name"] = s.name;
    if (!s.ns.empty()) n["namespace"] = s.ns;
    if (s.params && !s.params.IsNull()) n["params"] = s.params;
    for (const auto& [from, to] : s.remaps) n["remaps"][from] = to;
    if (s.initial_state != State::UNCONFIGURED) n["state"] = std::string(component::to_string(s.initial_state));
    if (!s.origin.empty()) n["origin"] = s.origin;
    for (const auto& [param, at] : s.param_origins) n["param_origins"][param] = at;
    list.push_back(n);
  }
  return list;
}

component::ComponentOptions options_for(const ComponentSpec& spec, std::shared_ptr<dds::Participant> participant) {
  component::ComponentOptions options;
  options.type = spec.type;
  options.name = spec.name.empty() ? default_name(spec.type) : spec.name;
  options.ns = spec.ns;
  options.params = spec.params;
  options.remaps = spec.remaps;
  options.participant = std::move(participant);
  return options;
}

component::Interfaces container_interfaces(const std::string& name) {
  component::Interfaces i;
  for (const char* service : {"load_component", "unload_component", "list_components"}) {
    const std::string topic = "exg/" + name + "/" + service;
    i.subscribe.insert(dds::request_topic(topic));
    i.publish.insert(dds::reply_topic(topic));
  }
  return i;
}

Container::Container(const std::string& name)
    : name_(name), participant_(std::make_shared<dds::Participant>("exg/" + name)), executor_(*participant_) {
  load_srv_ = std::make_unique<dds::Service<LoadComponentRequest, LoadComponentReply>>(
      *participant_, executor_, "exg/" + name + "/load_component", [this](const LoadComponentRequest& req) {
        ComponentSpec spec;
        spec.type = req.type;
        spec.name = req.name;
        spec.ns = req.ns;
        if (!req.params_yaml.empty()) spec.params = YAML::Load(req.params_yaml);
        for (const auto& kv : req.remaps) spec.remaps[kv.key] = kv.value;
        LoadComponentReply rep;
        rep.full_name = load(spec);
        rep.status.ok = true;
        return rep;
      });
  unload_srv_ = std::make_unique<dds::Service<UnloadComponentRequest, UnloadComponentReply>>(
      *participant_, executor_, "exg/" + name + "/unload_component", [this](const UnloadComponentRequest& req) {
        unload(req.full_name);
        UnloadComponentReply rep;
        rep.status.ok = true;
        return rep;
      });
  list_srv_ = std::make_unique<dds::Service<ListComponentsRequest, ListComponentsReply>>(
      *participant_, executor_, "exg/" + name + "/list_components", [this](const ListComponentsRequest&) {
        ListComponentsReply rep;
        rep.container = name_;
        rep.components = list();
        rep.status.ok = true;
        return rep;
      });
  executor_.start();
}

Container::~Container() {
  executor_.stop();
  shutdown_all();
}

std::string Container::load(const ComponentSpec& spec) {
  if (spec.origin.empty()) return load_here(spec);
  // From a launch file: the error says where in it.
  try {
    return load_here(spec);
  } catch (const component::ParamError& e) {
    const auto at = spec.param_origins.find(e.parameter());
    throw std::runtime_error((at == spec.param_origins.end() ? spec.origin : at->second) + ": " + e.what());
  } catch (const std::exception& e) {
    throw std::runtime_error(spec.origin + ": " + e.what());
  }
}

std::string Container::load_here(const ComponentSpec& spec) {
  load_plugin_for(spec.type);
  const component::ComponentOptions options = options_for(spec, participant_);
  const std::string full = component::full_name(options.ns, options.name);
  {
    std::lock_guard lock(mutex_);
    for (const auto& c : components_)
      if (c->full_name() == full)
        throw std::runtime_error("container '" + name_ + "' already has a component named '" + full + "'");
  }
  std::unique_ptr<component::Component> c = (*component::ComponentRegistry::instance().find(spec.type))(options);
  c->check_overrides();  // now rather than at configure, while we know where they came from
  c->start();
  for (auto t : component::path(State::UNCONFIGURED, spec.initial_state)) {
    const auto r = c->transition(t, "container " + name_);
    if (r.state == State::FINALIZED || !r.accepted || r.outcome != component::CallbackReturn::SUCCESS)
      throw std::runtime_error("component '" + full + "' failed to " + std::string(component::to_string(t)) + ": " +
                               r.message);
  }
  spdlog::info("[{}] loaded {} as '{}'", name_, spec.type, full);
  std::lock_guard lock(mutex_);
  components_.push_back(std::move(c));
  return full;
}

void Container::unload(const std::string& full_name) {
  std::unique_ptr<component::Component> c;
  {
    std::lock_guard lock(mutex_);
    auto it = std::find_if(components_.begin(), components_.end(),
                           [&](const auto& p) { return p->full_name() == full_name; });
    if (it == components_.end()) {
      std::string known;
      for (const auto& p : components_) known += (known.empty() ? "" : ", ") + p->full_name();
      throw std::runtime_error("container '" + name_ + "' has no component '" + full_name + "' (it has: " +
                               (known.empty() ? "none" : known) + ")");
    }
    c = std::move(*it);
    components_.erase(it);
  }
  if (c->state() != State::FINALIZED) c->transition(component::Transition::SHUTDOWN, "container " + name_);
  c->stop();
  spdlog::info("[{}] unloaded '{}'", name_, full_name);
}

std::vector<ComponentInfo> Container::list() const {
  std::lock_guard lock(mutex_);
  std::vector<ComponentInfo> out;
  for (const auto& c : components_) out.push_back(ComponentInfo{c->full_name(), c->type(), c->state()});
  return out;
}

void Container::shutdown_all() {
  while (true) {
    std::unique_ptr<component::Component> c;
    {
      std::lock_guard lock(mutex_);
      if (components_.empty()) return;
      c = std::move(components_.back());
      components_.pop_back();
    }
    const State s = c->state();
    // Deactivate first so an active component releases what it holds, as ROS 2 does.
    if (s == State::ACTIVE) c->transition(component::Transition::DEACTIVATE, "container " + name_);
    if (c->state() != State::FINALIZED) c->transition(component::Transition::SHUTDOWN, "container " + name_);
    c->stop();
  }
}

}  // namespace exg::container
