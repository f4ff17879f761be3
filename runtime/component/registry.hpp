// Component plugins: a process-wide registry of factories by type name, filled by
// EXG_REGISTER_COMPONENT when a plugin library is loaded.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "runtime/component/component.hpp"

namespace exg::component {

using Factory = std::function<std::unique_ptr<Component>(const ComponentOptions&)>;

class ComponentRegistry {
 public:
  static ComponentRegistry& instance();

  // Returns true so it can initialise a static. A second registration of a type wins
  // nothing: the first stays.
  bool add(const std::string& type, Factory factory);
  // nullptr when unknown.
  const Factory* find(const std::string& type) const;
  std::vector<std::string> types() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, Factory> factories_;
};

}  // namespace exg::component

#define EXG_DETAIL_CONCAT2(a, b) a##b
#define EXG_DETAIL_CONCAT(a, b) EXG_DETAIL_CONCAT2(a, b)

// Registers `Class` (constructible from const ComponentOptions&) as plugin type
// `type_name`, e.g. EXG_REGISTER_COMPONENT(demo::Talker, "demo::Talker").
#define EXG_REGISTER_COMPONENT(Class, type_name)                                                    \
  namespace {                                                                                        \
  [[maybe_unused]] const bool EXG_DETAIL_CONCAT(exg_registered_, __LINE__) =                         \
      ::exg::component::ComponentRegistry::instance().add(                                           \
          type_name, [](const ::exg::component::ComponentOptions& o) -> std::unique_ptr<::exg::component::Component> { \
            return std::make_unique<Class>(o);                                                       \
          });                                                                                        \
  }
