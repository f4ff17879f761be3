#include "runtime/container/plugin_loader.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "runtime/component/registry.hpp"

namespace exg::container {

namespace fs = std::filesystem;
using component::ComponentRegistry;

namespace {

std::mutex g_mutex;
std::set<std::string> g_loaded;

// Returns an error message, empty on success.
std::string load_library(const fs::path& path) {
  const std::string key = fs::weakly_canonical(path).string();
  if (g_loaded.count(key)) return "";
  if (!dlopen(key.c_str(), RTLD_NOW | RTLD_GLOBAL)) return dlerror();
  g_loaded.insert(key);
  return "";
}

std::vector<fs::path> plugin_files() {
  std::vector<fs::path> files;
  for (const auto& dir : plugin_dirs()) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".so" && e.path().filename().string().rfind("libexg_", 0) == 0)
        files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

std::vector<std::string> plugin_dirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("EXG_PLUGIN_PATH")) {
    std::stringstream ss(env);
    for (std::string d; std::getline(ss, d, ':');)
      if (!d.empty()) dirs.push_back(d);
  }
  dirs.push_back(EXG_PLUGIN_DIR);
  return dirs;
}

void load_plugin_for(const std::string& type) {
  auto& registry = ComponentRegistry::instance();
  if (registry.find(type)) return;
  std::lock_guard lock(g_mutex);
  std::vector<std::string> errors;
  const auto sep = type.find("::");
  if (sep != std::string::npos) {
    const std::string lib = "libexg_" + type.substr(0, sep) + ".so";
    for (const auto& dir : plugin_dirs()) {
      const fs::path p = fs::path(dir) / lib;
      if (!fs::exists(p)) continue;
      if (auto err = load_library(p); !err.empty()) errors.push_back(err);
      if (registry.find(type)) return;
    }
  }
  for (const auto& p : plugin_files()) {
    if (auto err = load_library(p); !err.empty()) errors.push_back(err);
    if (registry.find(type)) return;
  }
  std::string known;
  for (const auto& t : registry.types()) known += (known.empty() ? "" : ", ") + t;
  std::string dirs;
  for (const auto& d : plugin_dirs()) dirs += (dirs.empty() ? "" : ":") + d;
  std::string msg = "unknown component type '" + type + "' (searched " + dirs + "; known types: " +
                    (known.empty() ? "none" : known) + ")";
  for (const auto& e : errors) msg += "; " + e;
  throw std::runtime_error(msg);
}

std::vector<std::string> load_all_plugins() {
  std::lock_guard lock(g_mutex);
  for (const auto& p : plugin_files())
    if (auto err = load_library(p); !err.empty()) spdlog::warn("cannot load plugin {}: {}", p.string(), err);
  return ComponentRegistry::instance().types();
}

}  // namespace exg::container
