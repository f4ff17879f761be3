#include "runtime/component/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace exg::component {

namespace {

std::string fmt_number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::string describe(const YAML::Node& n) {
  if (!n || n.IsNull()) return "null";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

[[noreturn]] void bad_value(const ParamDecl& d, const YAML::Node& n, const std::string& expected) {
  throw ParamError("parameter '" + d.name + "': " + describe(n) + " is not " + expected, d.name);
}

template <class T>
T scalar_as(const ParamDecl& d, const YAML::Node& n, const std::string& expected) {
  if (!n.IsScalar()) bad_value(d, n, expected);
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    bad_value(d, n, expected);
  }
}

void check_range(const ParamDecl& d, double x, const std::string& shown) {
  if (std::isnan(x) || (d.min && x < *d.min) || (d.max && x > *d.max))
    throw ParamError("parameter '" + d.name + "' = " + shown + " is out of range " + d.range(), d.name);
}

}  // namespace

std::string to_string(ParamApply a) {
  switch (a) {
    case ParamApply::AT_CONFIGURE: return "at configure";
    case ParamApply::LIVE: return "live";
    case ParamApply::READ_ONLY: return "read-only";
  }
  return "?";
}

void Parameters::set_apply(const std::string& name, ParamApply apply) {
  decl(name);  // throws for an unknown name
  decls_.at(name).apply = apply;
}

std::string to_string(ParamType t) {
  switch (t) {
    case ParamType::BOOL: return "bool";
    case ParamType::INT: return "int";
    case ParamType::DOUBLE: return "double";
    case ParamType::STRING: return "string";
    case ParamType::DOUBLE_ARRAY: return "double[]";
    case ParamType::STRING_ARRAY: return "string[]";
  }
  return "?";
}

std::string to_yaml(const ParamValue& v) {
  YAML::Emitter e;
  e << YAML::Flow;
  std::visit([&](const auto& x) { e << x; }, v);
  return e.c_str();
}

std::string ParamDecl::range() const {
  if (!choices.empty()) {
    std::string s = "one of: ";
    for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
    return s;
  }
  if (!min && !max) return "";
  return "[" + (min ? fmt_number(*min) : std::string("-inf")) + ", " + (max ? fmt_number(*max) : std::string("inf")) +
         "]";
}

ParamValue parse_param(const ParamDecl& d, const YAML::Node& n) {
  switch (d.type()) {
    case ParamType::BOOL: return scalar_as<bool>(d, n, "a bool (true or false)");
    case ParamType::INT: {
      const auto x = scalar_as<int64_t>(d, n, "an integer");
      check_range(d, static_cast<double>(x), std::to_string(x));
      return x;
    }
    case ParamType::DOUBLE: {
      const auto x = scalar_as<double>(d, n, "a number");
      check_range(d, x, n.Scalar());
      return x;
    }
    case ParamType::STRING: {
      const auto s = scalar_as<std::string>(d, n, "a string");
      if (!d.choices.empty() && std::find(d.choices.begin(), d.choices.end(), s) == d.choices.end())
        throw ParamError("parameter '" + d.name + "' = '" + s + "' is not allowed; " + d.range(), d.name);
      return s;
    }
    case ParamType::DOUBLE_ARRAY: {
      if (!n.IsSequence()) bad_value(d, n, "a list of numbers");
      std::vector<double> xs;
      for (const auto& e : n) {
        xs.push_back(scalar_as<double>(d, e, "a list of numbers"));
        check_range(d, xs.back(), e.Scalar());
      }
      return xs;
    }
    case ParamType::STRING_ARRAY: {
      if (!n.IsSequence()) bad_value(d, n, "a list of strings");
      std::vector<std::string> xs;
      for (const auto& e : n) xs.push_back(scalar_as<std::string>(d, e, "a list of strings"));
      return xs;
    }
  }
  throw ParamError("parameter '" + d.name + "' has an unknown type");
}

void Parameters::declare(ParamDecl decl) {
  if (decls_.count(decl.name)) throw std::logic_error("parameter '" + decl.name + "' declared twice");
  // The default must satisfy its own range.
  YAML::Node def = YAML::Load(to_yaml(decl.default_value));
  parse_param(decl, def);
  values_[decl.name] = decl.default_value;
  order_.push_back(decl.name);
  const std::string name = decl.name;
  decls_.emplace(name, std::move(decl));
}

void Parameters::set(const std::string& name, const YAML::Node& value) {
  values_[name] = parse_param(decl(name), value);
}

void Parameters::set_all(const YAML::Node& map) {
  if (!map || map.IsNull()) return;
  if (!map.IsMap()) throw ParamError("parameters must be a map of name: value");
  for (const auto& kv : map) set(kv.first.as<std::string>(), kv.second);
}

const ParamDecl& Parameters::decl(const std::string& name) const {
  auto it = decls_.find(name);
  if (it == decls_.end()) {
    std::string known;
    for (const auto& n : order_) known += (known.empty() ? "" : ", ") + n;
    throw ParamError("unknown parameter '" + name + "' (declared: " + (known.empty() ? "none" : known) + ")", name);
  }
  return it->second;
}

const ParamValue& Parameters::value(const std::string& name) const {
  decl(name);
  return values_.at(name);
}

std::vector<std::string> Parameters::names() const { return order_; }

}  // namespace exg::component
