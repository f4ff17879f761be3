// Finds and loads the plugin library that provides a component type.
//
// Plugins live in the directories of EXG_PLUGIN_PATH (colon separated) and in the
// build's lib/exg_plugins. Type "demo::Talker" is looked for first in
// libexg_demo.so (components/<name>/ builds libexg_<name>.so), then in every plugin.
#pragma once
#include <string>
#include <vector>

namespace exg::container {

std::vector<std::string> plugin_dirs();

// Makes sure `type` is registered, loading its library if needed.
// @throws std::runtime_error naming the type, where it looked, and the known types.
void load_plugin_for(const std::string& type);

// Loads every plugin library found and returns all registered types.
std::vector<std::string> load_all_plugins();

}  // namespace exg::container
