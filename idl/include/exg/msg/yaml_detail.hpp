// Helpers the generated YAML conversions call; keeps generated code short and
// makes every decode error name its line and column.
#pragma once
#include <array>
#include <charconv>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace exg::msg::yaml_detail {

[[noreturn]] void fail(const YAML::Node& n, const std::string& what);
void check_map(const YAML::Node& n, std::initializer_list<const char*> keys, const char* type);
YAML::Node encode_enum(int32_t v, const std::vector<std::string>& names);
int32_t decode_enum(const YAML::Node& n, const std::vector<std::string>& names, const char* type);

template <class T>
YAML::Node encode_value(const T& v);

template <class T>
void decode_value(const YAML::Node& n, T& v);

template <class T>
YAML::Node encode_value(const T& v) {
  if constexpr (std::is_same_v<T, int8_t> || std::is_same_v<T, uint8_t>) {
    return YAML::Node(static_cast<int>(v));  // yaml-cpp would print a character
  } else if constexpr (std::is_same_v<T, char>) {
    return YAML::Node(std::string(1, v));
  } else if constexpr (std::is_floating_point_v<T>) {
    // Shortest text that reads back to the same value: 0.7854, not 0.78539999999999999.
    char buf[32];
    const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
    return YAML::Node(std::string(buf, end));
  } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
    return YAML::Node(v);
  } else if constexpr (requires { v.size(); v.begin(); }) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (const auto& e : v) n.push_back(encode_value(e));
    return n;
  } else {
    return YAML::convert<T>::encode(v);
  }
}

template <class T>
void decode_value(const YAML::Node& n, T& v) {
  if constexpr (std::is_same_v<T, int8_t> || std::is_same_v<T, uint8_t>) {
    int x = 0;
    decode_value(n, x);
    if (x < int(std::numeric_limits<T>::min()) || x > int(std::numeric_limits<T>::max()))
      fail(n, "value " + std::to_string(x) + " does not fit in 8 bits");
    v = static_cast<T>(x);
  } else if constexpr (std::is_same_v<T, char>) {
    auto s = n.as<std::string>();
    if (s.size() != 1) fail(n, "expected one character");
    v = s[0];
  } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
    if (!n.IsScalar()) fail(n, "expected a scalar");
    try {
      v = n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, "'" + n.Scalar() + "' is not a valid " +
                  (std::is_same_v<T, bool> ? "bool" : std::is_floating_point_v<T> ? "number" : "integer"));
    }
  } else if constexpr (requires { v.size(); v.begin(); }) {
    if (!n.IsSequence()) fail(n, "expected a sequence");
    if constexpr (requires { v.resize(0); }) {
      v.resize(n.size());
    } else if (n.size() != v.size()) {
      fail(n, "expected exactly " + std::to_string(v.size()) + " elements, got " + std::to_string(n.size()));
    }
    for (std::size_t i = 0; i < n.size(); ++i) {
      typename T::value_type e{};
      decode_value(n[i], e);
      v[i] = e;
    }
  } else {
    YAML::convert<T>::decode(n, v);
  }
}

template <class T>
void decode_field(const YAML::Node& n, const char* key, T& v) {
  if (const YAML::Node f = n[key]) decode_value(f, v);
}

}  // namespace exg::msg::yaml_detail
