// Every message type in idl/, by name, usable without knowing it at compile time:
// `exg topic echo` and `exg topic pub` work through this.
#pragma once
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <dds/dds.h>
#include <yaml-cpp/yaml.h>

#include "exg/msg/traits.hpp"

namespace exg::msg {

struct TypeInfo {
  std::string name;  // IDL scoped name, as DDS announces it: "exg::msg::Header"
  const dds_topic_descriptor_t* descriptor;
  // The type's IDL with every type it uses, each in its modules: the schema text a
  // recording's channel (encoding "omgidl") and the Foxglove bridge announce.
  std::string idl;
  // C sample (as dds_take returns it) to YAML.
  std::function<YAML::Node(const void* c_sample)> to_yaml;
  // Decodes YAML and writes it with `writer`; throws std::runtime_error on bad YAML,
  // returns the dds_write return code.
  std::function<dds_return_t(dds_entity_t writer, const YAML::Node& value)> write_yaml;
};

// All types generated from idl/ (defined in the generated yaml.cpp).
const std::vector<TypeInfo>& all_types();

// nullptr when `name` is not an exgrasp type.
const TypeInfo* find_type(std::string_view name);

template <class T>
TypeInfo make_type_info(std::string idl) {
  using Tr = Traits<T>;
  return TypeInfo{
      Tr::type_name, Tr::descriptor(), std::move(idl),
      [](const void* c) {
        T v;
        Tr::from_c(*static_cast<const typename Tr::C*>(c), v);
        return YAML::convert<T>::encode(v);
      },
      [](dds_entity_t writer, const YAML::Node& value) {
        T v{};
        if (value && !value.IsNull()) YAML::convert<T>::decode(value, v);
        Arena arena;
        typename Tr::C c;
        Tr::to_c(v, c, arena);
        return dds_write(writer, &c);
      }};
}

}  // namespace exg::msg
