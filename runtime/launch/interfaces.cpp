#include "runtime/launch/interfaces.hpp"

#include <memory>
#include <stdexcept>

#include "runtime/component/registry.hpp"
#include "runtime/container/container.hpp"
#include "runtime/container/plugin_loader.hpp"

namespace exg::launch {

std::map<std::string, component::Interfaces> container_interfaces(const LaunchDescription& d) {
  std::map<std::string, component::Interfaces> all;
  std::shared_ptr<dds::Participant> participant;  // made only if there is a component to construct
  for (const auto& p : d.processes) {
    if (p.components.empty()) continue;
    component::Interfaces mine = container::container_interfaces(p.name);
    for (const auto& spec : p.components) {
      container::load_plugin_for(spec.type);
      if (!participant) participant = std::make_shared<dds::Participant>("exg/launch_check");
      const component::ComponentOptions options = container::options_for(spec, participant);
      std::unique_ptr<component::Component> c;
      try {
        c = (*component::ComponentRegistry::instance().find(spec.type))(options);
      } catch (const std::exception& e) {
        throw std::runtime_error(spec.origin + ": " + spec.type + " cannot be constructed: " + e.what());
      }
      mine.publish.insert(c->interfaces().publish.begin(), c->interfaces().publish.end());
      mine.subscribe.insert(c->interfaces().subscribe.begin(), c->interfaces().subscribe.end());
    }
    all[p.name] = std::move(mine);
  }
  return all;
}

}  // namespace exg::launch
