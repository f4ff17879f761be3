// `exg launch --check`: everything a launch file says that can be known without
// starting a process. Component types are resolved against the plugins on disk (the
// libraries are loaded, as a container would), each component is constructed, which
// declares its parameters and creates nothing on DDS, and every parameter the file
// sets is checked against its declaration: name, type and range. Also: two
// components with one name anywhere in the launch, malformed remaps, and executables
// that are not on PATH. parse_launch_file has already checked the syntax, the args,
// the includes and the substitutions.
#pragma once
#include <string>
#include <vector>

#include "runtime/launch/launch_file.hpp"

namespace exg::launch {

// Every problem found, each as "file:line:column: message", in file order.
std::vector<std::string> check_launch(const LaunchDescription& d);

}  // namespace exg::launch
