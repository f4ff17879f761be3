// exg component|lifecycle|param|launch
#include <iostream>

#include <unistd.h>

#include "runtime/component/lifecycle.hpp"
#include "runtime/container/plugin_loader.hpp"
#include "runtime/dds/service.hpp"
#include "runtime/launch/check.hpp"
#include "runtime/launch/launch_file.hpp"
#include "runtime/launch/supervisor.hpp"
#include "tools/exg/cli_common.hpp"

namespace exg::cli {

namespace {

using namespace exg::msg;
using namespace std::chrono;

struct Options {
  std::string container, type, name, ns, param, value, transition, from, to, manager = "lifecycle_manager", file;
  std::vector<std::string> params, remaps, args;
  double timeout_s = 5.0;
  // Loading a plugin may dlopen libtorch (reposer_learned): seconds on a busy machine.
  double load_timeout_s = 30.0;
  double wait_s = 1.5;
  bool print_only = false;
  bool check_only = false;
  bool at_configure = false;
};

milliseconds to_ms(double seconds) { return milliseconds(static_cast<int64_t>(seconds * 1000)); }
milliseconds timeout_of(const Options& o) { return to_ms(o.timeout_s); }
milliseconds wait_of(const Options& o) { return to_ms(o.wait_s); }

// --timeout on a command that calls services, into `seconds` (Options::timeout_s, or
// a command's own where it waits longer).
void add_timeout(CLI::App* c, double& seconds, const char* what = "seconds to wait for the reply") {
  c->add_option("--timeout", seconds, what)->capture_default_str()->check(positive());
}
void add_timeout(CLI::App* c, Options& o, const char* what = "seconds to wait for the reply") {
  add_timeout(c, o.timeout_s, what);
}

template <class Req, class Rep>
Rep call(const std::string& service, Req req, milliseconds timeout) {
  dds::Client<Req, Rep> client(*participant(), service);
  Rep rep = client.call(std::move(req), timeout);
  if (!rep.status.ok) throw CliError(rep.status.message);
  return rep;
}
template <class Req, class Rep>
Rep call(const std::string& service, Req req, const Options& o) {
  return call<Req, Rep>(service, std::move(req), timeout_of(o));
}

std::pair<std::string, std::string> split_assign(const std::string& s, const char* what) {
  const auto pos = s.find(":=");
  if (pos == std::string::npos || pos == 0) throw CliError(std::string("expected ") + what + " as name:=value, got '" + s + "'");
  return {s.substr(0, pos), s.substr(pos + 2)};
}

// Names X of every "exg/X/<service>" that something serves: containers are found
// by list_components, components by change_state.
std::vector<std::string> discover_servers(const std::string& service, const Options& o) {
  const auto graph = settled_graph(wait_of(o));
  std::vector<std::string> out;
  const std::string suffix = "/" + service + "/request";
  for (const auto& [name, t] : graph->topics())
    if (name.size() > suffix.size() + 4 && name.rfind("exg/", 0) == 0 && name.ends_with(suffix) && !t.readers.empty())
      out.push_back(name.substr(4, name.size() - suffix.size() - 4));
  return out;
}

// ParameterType has ParamType's order (Component::describe casts one to the other).
std::string type_name(ParameterType t) { return component::to_string(static_cast<component::ParamType>(t)); }

std::vector<ParameterInfo> list_params(const Options& o) {
  return call<ListParametersRequest, ListParametersReply>("exg/" + o.name + "/list_parameters", {}, o).params;
}

void print_param(const ParameterInfo& p) {
  std::cout << p.name << ": " << p.value << "  # " << type_name(p.type) << ", default " << p.default_value
            << (p.range.empty() ? "" : ", " + p.range) << ", " << p.applies
            << (p.pending.empty() ? "" : " (" + p.pending + " at the next configure)") << " — " << p.description << "\n";
}

void add_component(CLI::App& app, std::shared_ptr<Options> o) {
  auto* c = app.add_subcommand("component", "component plugins and the containers that host them");
  c->require_subcommand(1);
  c->add_subcommand("types", "component types of the plugins on disk (EXG_PLUGIN_PATH and the build)")->callback([] {
    for (const auto& t : container::load_all_plugins()) std::cout << t << "\n";
  });
  auto* list = c->add_subcommand("list", "components in every running container (or in one)");
  list->add_option("container", o->container, "container name");
  add_timeout(list, *o, "seconds to wait for each reply");
  list->callback([o] {
    auto containers = o->container.empty() ? discover_servers("list_components", *o) : std::vector<std::string>{o->container};
    for (const auto& name : containers) {
      auto rep = call<ListComponentsRequest, ListComponentsReply>("exg/" + name + "/list_components", {}, *o);
      std::cout << name << ":\n";
      for (const auto& ci : rep.components)
        std::cout << "  " << ci.full_name << " [" << ci.type << "] " << component::to_string(ci.state) << "\n";
    }
  });
  auto* load = c->add_subcommand("load", "load a component into a running container");
  load->add_option("container", o->container, "container name")->required();
  load->add_option("type", o->type, "component type, e.g. demo::Talker")->required();
  load->add_option("--name", o->name, "component name (default: from the type)");
  load->add_option("--namespace", o->ns, "namespace");
  load->add_option("-p,--param", o->params, "parameter as name:=value (repeatable)");
  load->add_option("-r,--remap", o->remaps, "topic remap as from:=to (repeatable)");
  add_timeout(load, o->load_timeout_s);
  load->callback([o] {
    LoadComponentRequest req;
    req.type = o->type;
    req.name = o->name;
    req.ns = o->ns;
    YAML::Node params(YAML::NodeType::Map);
    for (const auto& p : o->params) {
      auto [k, v] = split_assign(p, "a parameter");
      params[k] = YAML::Load(v);
    }
    if (params.size()) {
      YAML::Emitter e;
      e << YAML::Flow << params;
      req.params_yaml = e.c_str();
    }
    for (const auto& r : o->remaps) {
      auto [k, v] = split_assign(r, "a remap");
      req.remaps.push_back(KeyValue{k, v});
    }
    auto rep = call<LoadComponentRequest, LoadComponentReply>("exg/" + o->container + "/load_component", req,
                                                              to_ms(o->load_timeout_s));
    std::cout << "loaded " << rep.full_name << " into " << o->container << "\n";
  });
  auto* unload = c->add_subcommand("unload", "shut down and unload a component");
  unload->add_option("container", o->container, "container name")->required();
  unload->add_option("name", o->name, "full component name")->required();
  unload->callback([o] {
    UnloadComponentRequest req;
    req.full_name = o->name;
    call<UnloadComponentRequest, UnloadComponentReply>("exg/" + o->container + "/unload_component", req, *o);
    std::cout << "unloaded " << o->name << "\n";
  });
}

void add_lifecycle(CLI::App& app, std::shared_ptr<Options> o) {
  auto* l = app.add_subcommand("lifecycle", "lifecycle states and transitions of components");
  l->require_subcommand(1);
  auto* get = l->add_subcommand("get", "current state of a component");
  get->add_option("name", o->name, "full component name")->required();
  add_timeout(get, *o);
  get->callback([o] {
    auto rep = call<GetStateRequest, GetStateReply>("exg/" + o->name + "/get_state", {}, *o);
    std::cout << component::to_string(rep.state) << "\n";
  });
  auto* set = l->add_subcommand("set", "trigger a transition: configure, cleanup, activate, deactivate, shutdown");
  set->add_option("name", o->name, "full component name")->required();
  set->add_option("transition", o->transition, "transition")
      ->required()
      ->check(CLI::IsMember({"configure", "cleanup", "activate", "deactivate", "shutdown"}));
  add_timeout(set, *o);
  set->callback([o] {
    ChangeStateRequest req;
    req.transition = *component::transition_from_string(o->transition);
    req.requester = "exg lifecycle set (pid " + std::to_string(getpid()) + ")";
    dds::Client<ChangeStateRequest, ChangeStateReply> client(*participant(), "exg/" + o->name + "/change_state");
    auto rep = client.call(req, timeout_of(*o));
    if (!rep.status.ok)
      throw CliError(o->transition + " " + rep.outcome + ": " + rep.status.message + " (now " +
                     std::string(component::to_string(rep.state)) + ")");
    std::cout << o->transition << ": " << rep.outcome << ", now " << component::to_string(rep.state) << "\n";
  });
  auto* list = l->add_subcommand("list", "every component in the domain with its state");
  add_timeout(list, *o, "seconds to wait for each reply");
  list->callback([o] {
    for (const auto& name : discover_servers("change_state", *o)) {
      std::string state;
      try {
        state = component::to_string(call<GetStateRequest, GetStateReply>("exg/" + name + "/get_state", {}, *o).state);
      } catch (const std::exception& e) {
        state = std::string("(") + e.what() + ")";
      }
      std::cout << name << ": " << state << "\n";
    }
  });
  auto* swap = l->add_subcommand(
      "swap",
      "replace the active component FROM by TO through the lifecycle manager: TO must appear and configure before FROM "
      "is touched, and on any failure FROM is active again and this exits 1 with the reason");
  swap->add_option("from", o->from, "component to deactivate")->required();
  swap->add_option("to", o->to, "component to activate instead")->required();
  swap->add_option("--manager", o->manager, "lifecycle manager name")->capture_default_str();
  add_timeout(swap, *o);
  swap->callback([o] {
    SwapRequest req;
    req.from = o->from;
    req.to = o->to;
    req.timeout_s = o->timeout_s;
    call<SwapRequest, SwapReply>("exg/" + o->manager + "/swap", req, *o);
    std::cout << "swapped: " << o->from << " -> " << o->to << "\n";
  });
}

// exg node list|info: the components (ROS 2's nodes) in the domain.
void add_node(CLI::App& app, std::shared_ptr<Options> o) {
  auto* n = app.add_subcommand("node", "components (as ROS 2 calls them, nodes) in the domain");
  n->require_subcommand(1);
  n->add_subcommand("list", "every component, by full name")->callback([o] {
    for (const auto& name : discover_servers("change_state", *o)) std::cout << name << "\n";
  });
  auto* info = n->add_subcommand("info", "a component's state, process, services and topics");
  info->add_option("name", o->name, "full component name")->required();
  add_timeout(info, *o, "seconds to wait for each reply");
  info->callback([o] {
    const auto topics = settled_graph(wait_of(*o))->topics();
    const std::string own = "exg/" + o->name + "/";
    if (!topics.count(own + "change_state/request"))
      throw CliError("no component '" + o->name + "' (see `exg node list`)");
    const auto state = call<GetStateRequest, GetStateReply>(own + "get_state", {}, *o).state;
    std::string process;  // the participant of the container that hosts it
    if (auto t = topics.find(own + "state"); t != topics.end() && !t->second.writers.empty())
      process = t->second.writers.front().participant_name;
    std::cout << o->name << "\n  state: " << component::to_string(state) << "\n  process: " << process << "\n";
    // Its own names (exg/<name>/...): services (request topics it reads) and topics.
    std::cout << "  services:\n";
    for (const auto& [name, t] : topics)
      if (name.rfind(own, 0) == 0 && name.ends_with("/request") && !t.readers.empty())
        std::cout << "    " << name.substr(0, name.size() - 8) << "\n";
    std::cout << "  topics:\n";
    for (const auto& [name, t] : topics)
      if (name.rfind(own, 0) == 0 && !name.ends_with("/request") && !name.ends_with("/reply"))
        std::cout << "    " << name << " [" << (t.types.empty() ? "?" : t.types.front()) << "]\n";
  });
}

void add_param(CLI::App& app, std::shared_ptr<Options> o) {
  auto* p = app.add_subcommand("param", "declared parameters of a component");
  p->require_subcommand(1);
  auto* get = p->add_subcommand("get", "value of a parameter");
  get->add_option("name", o->name, "full component name")->required();
  get->add_option("param", o->param, "parameter name")->required();
  add_timeout(get, *o);
  get->callback([o] {
    GetParameterRequest req;
    req.name = o->param;
    print_param(call<GetParameterRequest, GetParameterReply>("exg/" + o->name + "/get_parameter", req, *o).param);
  });
  auto* set = p->add_subcommand("set",
                                "set a parameter, checked against its type and range: a live one applies at once; one "
                                "read at configure is refused on a configured component (see --at-configure)");
  set->add_option("name", o->name, "full component name")->required();
  set->add_option("param", o->param, "parameter name")->required();
  set->add_option("value", o->value, "value as YAML")->required();
  set->add_flag("--at-configure", o->at_configure,
                "for a parameter read at configure, on a configured component: store the value for the next configure");
  add_timeout(set, *o);
  set->callback([o] {
    SetParameterRequest req;
    req.name = o->param;
    req.value = o->value;
    req.at_configure = o->at_configure;
    print_param(call<SetParameterRequest, SetParameterReply>("exg/" + o->name + "/set_parameter", req, *o).param);
  });
  auto* list = p->add_subcommand("list", "every parameter with its type, default, range and description");
  list->add_option("name", o->name, "full component name")->required();
  add_timeout(list, *o);
  list->callback([o] {
    for (const auto& pi : list_params(*o)) print_param(pi);
  });
  auto* describe = p->add_subcommand("describe", "a parameter's descriptor: type, range, when it takes effect");
  describe->add_option("name", o->name, "full component name")->required();
  describe->add_option("param", o->param, "parameter name")->required();
  add_timeout(describe, *o);
  describe->callback([o] {
    GetParameterRequest req;
    req.name = o->param;
    const auto pi = call<GetParameterRequest, GetParameterReply>("exg/" + o->name + "/get_parameter", req, *o).param;
    std::cout << "parameter: " << pi.name << "\n  type: " << type_name(pi.type) << "\n  value: " << pi.value
              << "\n  default: " << pi.default_value << "\n  range: " << (pi.range.empty() ? "any" : pi.range)
              << "\n  takes effect: " << pi.applies << (pi.pending.empty() ? "" : "\n  pending: " + pi.pending)
              << "\n  description: " << pi.description << "\n";
  });
  auto* dump = p->add_subcommand("dump", "every parameter's value as YAML, a file `param load` and params_file read");
  dump->add_option("name", o->name, "full component name")->required();
  add_timeout(dump, *o);
  dump->callback([o] {
    std::cout << "# exg param dump " << o->name << "\n";
    for (const auto& pi : list_params(*o)) std::cout << pi.name << ": " << pi.value << "\n";
  });
  auto* load = p->add_subcommand("load", "set every parameter a YAML file gives (as `param dump` writes it)");
  load->add_option("name", o->name, "full component name")->required();
  load->add_option("file", o->file, "YAML map of name: value")->required()->check(CLI::ExistingFile);
  load->add_flag("--at-configure", o->at_configure, "as for `param set`");
  add_timeout(load, *o, "seconds to wait for each reply");
  load->callback([o] {
    YAML::Node file;
    try {
      file = YAML::LoadFile(o->file);
    } catch (const YAML::Exception& e) {
      throw CliError(o->file + ": " + e.what());
    }
    if (!file.IsMap()) throw CliError(o->file + ": expected a map of parameter: value");
    // Unchanged values are skipped: a dumped file sets only what differs, and a
    // parameter read at configure that is not changed is not refused.
    std::map<std::string, std::string> now;
    for (const auto& pi : list_params(*o)) now[pi.name] = pi.value;
    int failed = 0;
    for (const auto& kv : file) {
      YAML::Emitter e;
      e << YAML::Flow << kv.second;
      SetParameterRequest req;
      req.name = kv.first.as<std::string>();
      req.value = e.c_str();
      req.at_configure = o->at_configure;
      if (auto it = now.find(req.name); it != now.end()) {
        YAML::Emitter current;
        current << YAML::Flow << YAML::Load(it->second);
        if (req.value == current.c_str()) continue;
      }
      try {
        print_param(call<SetParameterRequest, SetParameterReply>("exg/" + o->name + "/set_parameter", req, *o).param);
      } catch (const CliError& err) {
        std::cerr << "error: " << err.what() << "\n";
        ++failed;
      }
    }
    if (failed) throw CliError(std::to_string(failed) + " of the file's parameters were not set");
  });
}

void add_launch(CLI::App& app, std::shared_ptr<Options> o) {
  auto* l = app.add_subcommand("launch", "run a launch file: exg launch FILE [name:=value ...]");
  l->add_option("file", o->file, "launch file (YAML)")->required();
  l->add_option("args", o->args, "arg overrides, name:=value");
  l->add_flag("--check", o->check_only,
              "check the file without starting anything: component types against the plugins on disk, parameters "
              "against their declarations, duplicate names, remaps, commands on PATH; problems as file:line:col");
  l->add_flag("--print", o->print_only, "check as --check does, print the processes it would start, and exit");
  l->callback([o] {
    launch::LaunchDescription d;
    try {
      d = launch::parse_launch_file(o->file, launch::parse_arg_overrides(o->args));
    } catch (const launch::LaunchError& e) {
      throw CliError(e.what());
    }
    if (o->check_only || o->print_only) {
      const auto problems = launch::check_launch(d);
      for (const auto& p : problems) std::cerr << p << "\n";
      if (!problems.empty())
        throw CliError(o->file + ": " + std::to_string(problems.size()) + (problems.size() == 1 ? " problem" : " problems"));
      if (o->check_only) {
        std::size_t components = 0;
        for (const auto& p : d.processes) components += p.components.size();
        std::cout << o->file << ": " << d.processes.size() << " processes, " << components
                  << " components, no problems\n";
        return;
      }
    }
    if (o->print_only) {
      for (const auto& p : d.processes) {
        std::cout << p.name << (p.respawn ? " (respawn)" : "") << ":";
        for (const auto& a : p.argv) std::cout << " " << a;
        std::cout << "\n";
      }
      return;
    }
    const int rc = launch::Supervisor(d.processes).run();
    if (rc != 0) throw CliError("a process failed with exit code " + std::to_string(rc));
  });
}

}  // namespace

void add_system_commands(CLI::App& app) {
  auto o = std::make_shared<Options>();
  add_component(app, o);
  add_lifecycle(app, o);
  add_node(app, o);
  add_param(app, o);
  add_launch(app, o);
}

}  // namespace exg::cli
