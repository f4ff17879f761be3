// Declared parameters: every parameter has a type, a default, an optional range and
// a one-line description. Values come from YAML (parameter files, launch files, the
// CLI) and are checked against the declaration; a bad value is reported with the
// parameter's name and its allowed range. No DDS in here.
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace exg::component {

using ParamValue = std::variant<bool, int64_t, double, std::string, std::vector<double>, std::vector<std::string>>;

enum class ParamType { BOOL, INT, DOUBLE, STRING, DOUBLE_ARRAY, STRING_ARRAY };

// When a new value takes effect (as rcl's parameter descriptors say): read by the
// component at configure (the default: a value set while it is configured would change
// nothing, so it is refused or stored for the next configure), read where it is used
// or applied by a callback at once (live), or never changed after launch (read-only).
enum class ParamApply { AT_CONFIGURE, LIVE, READ_ONLY };
std::string to_string(ParamApply a);  // "at configure", "live", "read-only"

struct ParamDecl {
  std::string name;
  ParamValue default_value;
  std::string description;
  std::optional<double> min;  // inclusive; for numbers and the elements of number arrays
  std::optional<double> max;
  std::vector<std::string> choices;  // for strings: the allowed values, empty for any
  ParamApply apply = ParamApply::AT_CONFIGURE;

  ParamType type() const { return static_cast<ParamType>(default_value.index()); }
  std::string range() const;  // "[0.1, 1000]", "one of: a, b", or ""
};

// A bad parameter value; `parameter()` names it (empty when it is no one parameter).
class ParamError : public std::runtime_error {
 public:
  explicit ParamError(const std::string& what, std::string parameter = "")
      : std::runtime_error(what), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

std::string to_string(ParamType t);
std::string to_yaml(const ParamValue& v);

class Parameters {
 public:
  // @throws std::logic_error when `name` is declared twice or the default is out of range.
  void declare(ParamDecl decl);

  template <class T>
  void declare(const std::string& name, T default_value, const std::string& description,
               std::optional<double> min = std::nullopt, std::optional<double> max = std::nullopt) {
    ParamDecl d{name, ParamValue{}, description, min, max, {}};
    if constexpr (std::is_same_v<T, bool>) d.default_value = default_value;
    else if constexpr (std::is_integral_v<T>) d.default_value = static_cast<int64_t>(default_value);
    else if constexpr (std::is_floating_point_v<T>) d.default_value = static_cast<double>(default_value);
    else if constexpr (std::is_convertible_v<T, std::string>) d.default_value = std::string(default_value);
    else d.default_value = default_value;
    declare(std::move(d));
  }

  // Parses `value` as the declared type and checks its range, then stores it.
  // @throws ParamError naming the parameter, the value and what is allowed.
  void set(const std::string& name, const YAML::Node& value);

  // Sets every entry of a YAML map; the first bad entry throws (nothing after it is set).
  void set_all(const YAML::Node& map);

  template <class T>
  T get(const std::string& name) const {
    const ParamValue& v = value(name);
    if constexpr (std::is_same_v<T, bool>) return std::get<bool>(v);
    else if constexpr (std::is_integral_v<T>) return static_cast<T>(std::get<int64_t>(v));
    else if constexpr (std::is_floating_point_v<T>) return static_cast<T>(std::get<double>(v));
    else return std::get<T>(v);
  }

  // @throws ParamError when `name` is not declared.
  const ParamValue& value(const std::string& name) const;
  const ParamDecl& decl(const std::string& name) const;
  // @throws ParamError when `name` is not declared.
  void set_apply(const std::string& name, ParamApply apply);
  bool has(const std::string& name) const { return decls_.count(name) != 0; }
  std::vector<std::string> names() const;  // declaration order

 private:
  std::map<std::string, ParamDecl> decls_;
  std::map<std::string, ParamValue> values_;
  std::vector<std::string> order_;
};

// Parses `value` as a value of `decl`'s type and checks it; throws ParamError.
ParamValue parse_param(const ParamDecl& decl, const YAML::Node& value);

}  // namespace exg::component
