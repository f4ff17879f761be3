#include "runtime/component/registry.hpp"

namespace exg::component {

ComponentRegistry& ComponentRegistry::instance() {
  static ComponentRegistry registry;
  return registry;
}

bool ComponentRegistry::add(const std::string& type, Factory factory) {
  std::lock_guard lock(mutex_);
  factories_.emplace(type, std::move(factory));
  return true;
}

const Factory* ComponentRegistry::find(const std::string& type) const {
  std::lock_guard lock(mutex_);
  auto it = factories_.find(type);
  return it == factories_.end() ? nullptr : &it->second;
}

std::vector<std::string> ComponentRegistry::types() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [t, f] : factories_) out.push_back(t);
  return out;
}

}  // namespace exg::component
