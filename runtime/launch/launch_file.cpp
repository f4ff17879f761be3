#include "runtime/launch/launch_file.hpp"

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <regex>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "runtime/container/container.hpp"

namespace exg::launch {

namespace fs = std::filesystem;

namespace {

struct Scope {
  std::string file;
  std::string dirname;
  std::map<std::string, std::string> args;  // declared so far, with values
  std::map<std::string, std::string> overrides;
  std::set<std::string> used_overrides;
  std::string ns;
};

class Parser {
 public:
  explicit Parser(LaunchDescription& out) : out_(out) {}

  void parse_file(const std::string& path, const std::map<std::string, std::string>& overrides, const std::string& ns,
                  const std::string& included_from) {
    // The overloads that report errors instead of throwing them: a path the system
    // refuses (too long, say) is a launch file that cannot be read, not a crash.
    std::error_code ec;
    fs::path abs = fs::absolute(path, ec);
    if (!ec) abs = fs::weakly_canonical(abs, ec);
    const fs::file_status status = ec ? fs::file_status{} : fs::status(abs, ec);
    if (!fs::exists(status))
      throw LaunchError(included_from + "launch file '" + path + "' does not exist" +
                        (ec && ec != std::errc::no_such_file_or_directory ? " (" + ec.message() + ")" : ""));
    // yaml-cpp reading a directory ends the process (the stream's error escapes a
    // noexcept frame), so say what it is first.
    if (!fs::is_regular_file(status)) throw LaunchError(included_from + "launch file '" + path + "' is not a file");
    for (const auto& f : stack_)
      if (f == abs.string()) {
        std::string chain;
        for (const auto& s : stack_) chain += s + " -> ";
        throw LaunchError(included_from + "cyclic include: " + chain + abs.string());
      }
    YAML::Node root;
    try {
      root = YAML::LoadFile(abs.string());
    } catch (const YAML::ParserException& e) {
      throw LaunchError(abs.string() + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                        ": invalid YAML: " + e.msg);
    }
    stack_.push_back(abs.string());
    Scope scope{abs.string(), abs.parent_path().string(), {}, overrides, {}, ns};
    if (!root.IsMap() || !root["launch"])
      fail(scope, root, "expected a map with the key 'launch' holding a list of entities");
    check_keys(scope, root, {"launch"});
    try {
      parse_entities(scope, root["launch"]);
    } catch (const YAML::Exception& e) {
      // A conversion the checks above did not foresee: still say where.
      const int line = e.mark.is_null() ? 1 : e.mark.line + 1, column = e.mark.is_null() ? 1 : e.mark.column + 1;
      throw LaunchError(abs.string() + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + e.msg);
    }
    for (const auto& [name, value] : overrides)
      if (!scope.used_overrides.count(name)) {
        std::string declared;
        for (const auto& [a, v] : scope.args) declared += (declared.empty() ? "" : ", ") + a;
        throw LaunchError(included_from + abs.string() + ": no arg '" + name + "' is declared (declared: " +
                          (declared.empty() ? "none" : declared) + ")");
      }
    stack_.pop_back();
  }

 private:
  [[noreturn]] static void fail(const Scope& s, const YAML::Node& n, const std::string& what) {
    const auto m = n.Mark();
    throw LaunchError(s.file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": " + what);
  }
  // "file:line:column" of `n`.
  static std::string located(const Scope& s, const YAML::Node& n) {
    const auto m = n.Mark();
    return s.file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  }
  static std::string where(const Scope& s, const YAML::Node& n) {
    const auto m = n.Mark();
    return s.file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": ";
  }

  static void check_keys(const Scope& s, const YAML::Node& map, std::initializer_list<const char*> allowed) {
    if (!map.IsMap()) fail(s, map, "expected a map");
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) fail(s, kv.first, "expected a key name");
      const auto key = kv.first.Scalar();
      bool ok = false;
      std::string list;
      for (const char* a : allowed) {
        ok = ok || key == a;
        list += (list.empty() ? "" : ", ") + std::string(a);
      }
      if (!ok) fail(s, kv.first, "unknown key '" + key + "' (expected one of: " + list + ")");
    }
  }

  // Applies $(var x), $(env X [default]) and $(dirname) to a scalar.
  std::string subst(Scope& s, const YAML::Node& n) {
    if (!n.IsScalar()) fail(s, n, "expected a scalar value");
    static const std::regex re(R"(\$\(([a-z]+)((?:\s+[^)\s]+)*)\s*\))");
    const std::string& text = n.Scalar();
    std::string out;
    auto begin = std::sregex_iterator(text.begin(), text.end(), re);
    std::size_t last = 0;
    for (auto it = begin; it != std::sregex_iterator(); ++it) {
      const auto& m = *it;
      out += text.substr(last, m.position() - last);
      last = m.position() + m.length();
      std::vector<std::string> words;
      std::istringstream ws(m[2].str());
      for (std::string w; ws >> w;) words.push_back(w);
      const std::string kind = m[1];
      if (kind == "var") {
        if (words.size() != 1) fail(s, n, "$(var NAME) takes exactly one name");
        auto a = s.args.find(words[0]);
        if (a == s.args.end()) {
          std::string declared;
          for (const auto& [k, v] : s.args) declared += (declared.empty() ? "" : ", ") + k;
          fail(s, n, "unknown arg '" + words[0] + "' in $(var " + words[0] + ") (declared before this point: " +
                         (declared.empty() ? "none" : declared) + ")");
        }
        out += a->second;
      } else if (kind == "env") {
        if (words.empty() || words.size() > 2) fail(s, n, "$(env NAME [DEFAULT]) takes a name and an optional default");
        const char* v = std::getenv(words[0].c_str());
        if (v) out += v;
        else if (words.size() == 2) out += words[1];
        else fail(s, n, "environment variable '" + words[0] + "' is not set and $(env) has no default");
      } else if (kind == "dirname") {
        if (!words.empty()) fail(s, n, "$(dirname) takes no arguments");
        out += s.dirname;
      } else {
        fail(s, n, "unknown substitution $(" + kind + ") (expected var, env or dirname)");
      }
    }
    return out + text.substr(last);
  }

  YAML::Node subst_tree(Scope& s, const YAML::Node& n) {
    if (n.IsScalar()) {
      YAML::Node out(subst(s, n));
      return out;
    }
    if (n.IsSequence()) {
      YAML::Node out(YAML::NodeType::Sequence);
      for (const auto& e : n) out.push_back(subst_tree(s, e));
      return out;
    }
    if (n.IsMap()) {
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& kv : n) out[kv.first.as<std::string>()] = subst_tree(s, kv.second);
      return out;
    }
    return YAML::Node();
  }

  bool as_bool(Scope& s, const YAML::Node& n) {
    const std::string v = subst(s, n);
    if (v == "true" || v == "True" || v == "yes") return true;
    if (v == "false" || v == "False" || v == "no") return false;
    fail(s, n, "expected a bool (true or false), got '" + v + "'");
  }
  double as_number(Scope& s, const YAML::Node& n, double min) {
    const std::string v = subst(s, n);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0') fail(s, n, "expected a number, got '" + v + "'");
    if (x < min) fail(s, n, "expected a number >= " + std::to_string(min) + ", got '" + v + "'");
    return x;
  }
  const YAML::Node& expect_map(Scope& s, const YAML::Node& n, const char* what) {
    if (!n.IsMap()) fail(s, n, std::string("expected a map for ") + what);
    return n;
  }

  void parse_entities(Scope& s, const YAML::Node& list) {
    if (!list.IsSequence()) fail(s, list, "expected a list of entities (arg, include, group, container, executable)");
    for (const auto& item : list) {
      if (!item.IsMap() || item.size() != 1)
        fail(s, item, "expected an entity: a map with one key (arg, include, group, container, executable)");
      const auto kind = item.begin()->first.as<std::string>();
      const YAML::Node body = item.begin()->second;
      if (kind != "arg" && kind != "include" && kind != "group" && kind != "container" && kind != "executable")
        fail(s, item.begin()->first, "unknown entity '" + kind + "' (expected arg, include, group, container, executable)");
      if (kind != "arg" && body.IsMap() && !enabled(s, body)) continue;
      if (kind == "arg") parse_arg(s, expect_map(s, body, "arg"));
      else if (kind == "include") parse_include(s, expect_map(s, body, "include"));
      else if (kind == "group") parse_group(s, expect_map(s, body, "group"));
      else if (kind == "container") parse_container(s, expect_map(s, body, "container"));
      else parse_executable(s, expect_map(s, body, "executable"));
    }
  }

  // ROS 2 launch's `if` and `unless` on an include, group, container or executable:
  // a bool (after substitution) that keeps or drops the entity, e.g. one host's share
  // of a system (`if: $(var compute_host)`).
  bool enabled(Scope& s, const YAML::Node& n) {
    if (n["if"] && !as_bool(s, n["if"])) return false;
    if (n["unless"] && as_bool(s, n["unless"])) return false;
    return true;
  }

  void parse_arg(Scope& s, const YAML::Node& n) {
    check_keys(s, n, {"name", "default", "description"});
    if (!n["name"]) fail(s, n, "an arg needs a name");
    const std::string name = subst(s, n["name"]);
    if (auto o = s.overrides.find(name); o != s.overrides.end()) {
      s.args[name] = o->second;
      s.used_overrides.insert(name);
    } else if (n["default"]) {
      s.args[name] = subst(s, n["default"]);
    } else {
      fail(s, n, "arg '" + name + "' has no default and was not given (pass " + name + ":=VALUE)");
    }
  }

  void parse_include(Scope& s, const YAML::Node& n) {
    check_keys(s, n, {"file", "args", "if", "unless"});
    if (!n["file"]) fail(s, n, "an include needs a file");
    std::string file = subst(s, n["file"]);
    if (fs::path(file).is_relative()) file = (fs::path(s.dirname) / file).string();
    std::map<std::string, std::string> args;
    if (n["args"]) {
      expect_map(s, n["args"], "include args");
      for (const auto& kv : n["args"]) args[kv.first.as<std::string>()] = subst(s, kv.second);
    }
    parse_file(file, args, s.ns, where(s, n["file"]));
  }

  void parse_group(Scope& s, const YAML::Node& n) {
    check_keys(s, n, {"namespace", "launch", "if", "unless"});
    Scope inner = s;
    if (n["namespace"]) inner.ns = component::full_name(s.ns, subst(s, n["namespace"]));
    if (!n["launch"]) fail(s, n, "a group needs a 'launch' list");
    parse_entities(inner, n["launch"]);
    // Args declared inside a group stay visible after it, as in ROS 2 launch.
    for (const auto& [k, v] : inner.args) s.args.emplace(k, v);
    s.used_overrides.insert(inner.used_overrides.begin(), inner.used_overrides.end());
  }

  void parse_common(Scope& s, const YAML::Node& n, ProcessSpec& p) {
    if (!n["name"]) fail(s, n, "a process needs a name");
    p.name = component::full_name(s.ns, subst(s, n["name"]));
    if (n["respawn"]) p.respawn = as_bool(s, n["respawn"]);
    if (n["respawn_delay"]) p.respawn_delay_s = as_number(s, n["respawn_delay"], 0.0);
    if (n["respawn_max_delay"]) p.respawn_max_delay_s = as_number(s, n["respawn_max_delay"], 0.0);
    if (n["respawn_max_failures"]) {
      const double f = as_number(s, n["respawn_max_failures"], 1.0);
      if (f != static_cast<int>(f)) fail(s, n["respawn_max_failures"], "expected a whole number of failures");
      p.respawn_max_failures = static_cast<int>(f);
    }
    if (n["respawn_window"]) p.respawn_window_s = as_number(s, n["respawn_window"], 0.0);
    if (n["env"]) {
      expect_map(s, n["env"], "env");
      for (const auto& kv : n["env"]) p.env[kv.first.as<std::string>()] = subst(s, kv.second);
    }
    p.origin = located(s, n);
    for (const auto& other : out_.processes)
      if (other.name == p.name) fail(s, n["name"], "a process named '" + p.name + "' exists already (" + other.origin + ")");
  }

  void parse_container(Scope& s, const YAML::Node& n) {
    check_keys(s, n, {"name", "respawn", "respawn_delay", "respawn_max_delay", "respawn_max_failures", "respawn_window", "env",
                      "components", "if", "unless"});
    ProcessSpec p;
    parse_common(s, n, p);
    std::vector<container::ComponentSpec> specs;
    if (n["components"]) {
      if (!n["components"].IsSequence()) fail(s, n["components"], "expected a list of components");
      for (const auto& c : n["components"]) {
        expect_map(s, c, "a component");
        check_keys(s, c, {"type", "name", "namespace", "params", "params_file", "remaps", "state"});
        if (!c["type"]) fail(s, c, "a component needs a type");
        YAML::Node spec(YAML::NodeType::Map);
        spec["type"] = subst(s, c["type"]);
        if (c["name"]) spec["name"] = subst(s, c["name"]);
        spec["namespace"] = component::full_name(s.ns, c["namespace"] ? subst(s, c["namespace"]) : "");
        YAML::Node params(YAML::NodeType::Map);
        if (c["params_file"]) {
          std::string file = subst(s, c["params_file"]);
          if (fs::path(file).is_relative()) file = (fs::path(s.dirname) / file).string();
          if (std::error_code ec; !fs::exists(file, ec))
            fail(s, c["params_file"], "parameter file '" + file + "' does not exist");
          YAML::Node loaded;
          try {
            loaded = YAML::LoadFile(file);
          } catch (const YAML::ParserException& e) {
            throw LaunchError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                              ": invalid YAML: " + e.msg);
          }
          if (!loaded.IsMap()) fail(s, c["params_file"], "parameter file '" + file + "' must hold a map of name: value");
          const Scope in_file{file, fs::path(file).parent_path().string(), {}, {}, {}, s.ns};
          for (const auto& kv : loaded) {
            if (!kv.first.IsScalar()) fail(in_file, kv.first, "expected a parameter name");
            params[kv.first.Scalar()] = kv.second;
            spec["param_origins"][kv.first.Scalar()] = located(in_file, kv.second);
          }
        }
        if (c["params"]) {
          expect_map(s, c["params"], "params");
          for (const auto& kv : c["params"]) {
            if (!kv.first.IsScalar()) fail(s, kv.first, "expected a parameter name");
            params[kv.first.Scalar()] = subst_tree(s, kv.second);
            spec["param_origins"][kv.first.Scalar()] = located(s, kv.second);
          }
        }
        if (params.size()) spec["params"] = params;
        spec["origin"] = located(s, c);
        if (c["remaps"]) {
          expect_map(s, c["remaps"], "remaps");
          for (const auto& kv : c["remaps"]) spec["remaps"][kv.first.as<std::string>()] = subst(s, kv.second);
        }
        if (c["state"]) {
          const std::string st = subst(s, c["state"]);
          if (st != "unconfigured" && st != "inactive" && st != "active")
            fail(s, c["state"], "state must be one of: unconfigured, inactive, active");
          spec["state"] = st;
        }
        YAML::Node one(YAML::NodeType::Sequence);
        one.push_back(spec);
        try {
          specs.push_back(container::parse_specs(one).front());  // the same checks the container makes
        } catch (const std::exception& e) {
          fail(s, c, e.what());
        }
      }
    }
    YAML::Emitter e;
    e << YAML::Flow << container::specs_to_yaml(specs);
    p.argv = {std::string(EXG_BIN_DIR) + "/exg_container", "--name", p.name, "--spec", e.c_str()};
    p.components = std::move(specs);
    out_.processes.push_back(std::move(p));
  }

  void parse_executable(Scope& s, const YAML::Node& n) {
    check_keys(s, n, {"name", "cmd", "respawn", "respawn_delay", "respawn_max_delay", "respawn_max_failures",
                      "respawn_window", "env", "if", "unless"});
    ProcessSpec p;
    parse_common(s, n, p);
    if (!n["cmd"]) fail(s, n, "an executable needs a cmd (a string or a list)");
    if (n["cmd"].IsSequence()) {
      for (const auto& a : n["cmd"]) p.argv.push_back(subst(s, a));
    } else {
      std::istringstream ws(subst(s, n["cmd"]));
      for (std::string w; ws >> w;) p.argv.push_back(w);
    }
    if (p.argv.empty()) fail(s, n["cmd"], "cmd is empty");
    out_.processes.push_back(std::move(p));
  }

  LaunchDescription& out_;
  std::vector<std::string> stack_;
};

}  // namespace

LaunchDescription parse_launch_file(const std::string& path, const std::map<std::string, std::string>& args) {
  LaunchDescription d;
  Parser(d).parse_file(path, args, "", "");
  return d;
}

std::map<std::string, std::string> parse_arg_overrides(const std::vector<std::string>& items) {
  std::map<std::string, std::string> out;
  for (const auto& item : items) {
    const auto pos = item.find(":=");
    if (pos == std::string::npos || pos == 0)
      throw LaunchError("expected an argument of the form name:=value, got '" + item + "'");
    out[item.substr(0, pos)] = item.substr(pos + 2);
  }
  return out;
}

}  // namespace exg::launch
