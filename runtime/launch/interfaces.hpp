// The topics each container of a launch file uses, known without starting it: every
// component it hosts is constructed (as `exg launch --check` does: plugins loaded,
// nothing made on DDS but its log writer) with the name, namespace and remaps the
// file gives it, and declares its topics; the container adds its own services. What
// `exg security create-enclave --launch` grants each container's enclave.
#pragma once
#include <map>
#include <string>

#include "runtime/component/component.hpp"
#include "runtime/launch/launch_file.hpp"

namespace exg::launch {

// Container name -> the union of its components' interfaces and its own. Executables
// that are not containers are left out (their topics cannot be known from the file).
// @throws std::runtime_error when a component type cannot be loaded or constructed.
std::map<std::string, component::Interfaces> container_interfaces(const LaunchDescription& d);

}  // namespace exg::launch
