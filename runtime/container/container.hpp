// A process that hosts components: loads plugins at runtime and serves
// exg/<container>/{load_component,unload_component,list_components}.
#pragma once
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "runtime/component/component.hpp"

namespace exg::container {

struct ComponentSpec {
  std::string type;
  std::string name;  // empty: the part of the type after "::", lower-cased
  std::string ns;
  YAML::Node params;
  std::map<std::string, std::string> remaps;
  // Brought to this state right after loading (unconfigured: left to a manager).
  component::State initial_state = component::State::UNCONFIGURED;
  // Where the launch file declared it ("file:line:column") and each of its
  // parameters: a load that fails says where to look.
  std::string origin;
  std::map<std::string, std::string> param_origins;
};

// The name a component of `type` gets when its spec names none: "demo::Talker" -> "talker".
std::string default_name(const std::string& type);

// Parses a YAML list of component specs (what `exg launch` passes to exg_container).
// @throws std::runtime_error with line and column on a malformed spec.
std::vector<ComponentSpec> parse_specs(const YAML::Node& list);

// What a component of `spec` is constructed with, on `participant`: its type, its name
// (default_name when the spec gives none), namespace, parameters and remaps.
component::ComponentOptions options_for(const ComponentSpec& spec, std::shared_ptr<dds::Participant> participant);

// The topics container `name` itself uses (its load, unload and list services), as a
// component's interfaces() says them.
component::Interfaces container_interfaces(const std::string& name);
YAML::Node specs_to_yaml(const std::vector<ComponentSpec>& specs);

class Container {
 public:
  explicit Container(const std::string& name);
  ~Container();  // shuts every component down, in reverse load order

  // Loads, constructs and starts a component. Returns its full name.
  // @throws std::runtime_error on an unknown type, a duplicate name, or a failing
  //         initial transition; from a launch file (`spec.origin`), prefixed with
  //         where it or the parameter at fault is declared.
  std::string load(const ComponentSpec& spec);
  // @throws std::runtime_error when no component has that full name.
  void unload(const std::string& full_name);
  std::vector<exg::msg::ComponentInfo> list() const;
  // Shuts down and destroys all components in reverse order.
  void shutdown_all();

  const std::string& name() const { return name_; }
  dds::Participant& participant() { return *participant_; }

 private:
  std::string load_here(const ComponentSpec& spec);

  std::string name_;
  std::shared_ptr<dds::Participant> participant_;
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<component::Component>> components_;  // load order
  dds::Executor executor_;
  std::unique_ptr<dds::Service<exg::msg::LoadComponentRequest, exg::msg::LoadComponentReply>> load_srv_;
  std::unique_ptr<dds::Service<exg::msg::UnloadComponentRequest, exg::msg::UnloadComponentReply>> unload_srv_;
  std::unique_ptr<dds::Service<exg::msg::ListComponentsRequest, exg::msg::ListComponentsReply>> list_srv_;
};

}  // namespace exg::container
