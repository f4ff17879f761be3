#include "exg/msg/type_registry.hpp"

#include <algorithm>
#include <limits>

#include "exg/msg/yaml_detail.hpp"

namespace exg::msg {

const TypeInfo* find_type(std::string_view name) {
  const auto& types = all_types();
  auto it = std::find_if(types.begin(), types.end(), [&](const TypeInfo& t) { return t.name == name; });
  return it == types.end() ? nullptr : &*it;
}

namespace yaml_detail {

void fail(const YAML::Node& n, const std::string& what) {
  const auto m = n.Mark();
  if (m.is_null()) throw std::runtime_error(what);
  throw std::runtime_error("line " + std::to_string(m.line + 1) + ", column " + std::to_string(m.column + 1) + ": " +
                           what);
}

void check_map(const YAML::Node& n, std::initializer_list<const char*> keys, const char* type) {
  if (!n.IsMap()) fail(n, std::string("expected a map for ") + type);
  for (const auto& kv : n) {
    const auto key = kv.first.as<std::string>();
    if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; })) {
      std::string allowed;
      for (const char* k : keys) allowed += std::string(allowed.empty() ? "" : ", ") + k;
      fail(kv.first, "unknown field '" + key + "' in " + type + " (fields: " + allowed + ")");
    }
  }
}

YAML::Node encode_enum(int32_t v, const std::vector<std::string>& names) {
  if (v >= 0 && static_cast<std::size_t>(v) < names.size()) return YAML::Node(names[v]);
  return YAML::Node(v);
}

int32_t decode_enum(const YAML::Node& n, const std::vector<std::string>& names, const char* type) {
  if (!n.IsScalar()) fail(n, std::string("expected a ") + type + " name");
  auto it = std::find(names.begin(), names.end(), n.Scalar());
  if (it != names.end()) return static_cast<int32_t>(it - names.begin());
  std::string allowed;
  for (const auto& k : names) allowed += (allowed.empty() ? "" : ", ") + k;
  fail(n, "'" + n.Scalar() + "' is not a " + type + " (one of: " + allowed + ")");
}

}  // namespace yaml_detail
}  // namespace exg::msg
