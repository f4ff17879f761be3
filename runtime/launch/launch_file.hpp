// YAML launch files in the spirit of ROS 2's launch YAML.
//
//   launch:
//     - arg: {name: rate_hz, default: "10", description: messages per second}
//     - include: {file: $(dirname)/other.yaml, args: {x: "1"}}
//     - group:
//         namespace: robot1
//         launch: [ ...entities... ]
//     - container:                     # an exg_container process
//         name: talker_container
//         respawn: true                # default false
//         respawn_delay: 1.0           # seconds, default 1; doubles after each quick death
//         respawn_max_delay: 30        # seconds, where the doubling stops
//         respawn_max_failures: 5      # quick deaths in a row before giving up
//         respawn_window: 10           # seconds; a run this long is not a quick death
//         components:
//           - type: demo::Talker
//             name: talker
//             params: {rate_hz: $(var rate_hz)}
//             params_file: $(dirname)/talker.yaml   # merged under params
//             remaps: {chatter: exg/chatter}
//             state: active            # unconfigured (default), inactive, active
//     - executable: {name: perf, cmd: [ddsperf, pub], respawn: false, env: {K: V}}
//
// Substitutions in any scalar: $(var NAME), $(env NAME [DEFAULT]), $(dirname).
// Every error names file:line:column and what was expected.
#pragma once
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/container/container.hpp"

namespace exg::launch {

class LaunchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ProcessSpec {
  std::string name;
  std::vector<std::string> argv;
  bool respawn = false;
  double respawn_delay_s = 1.0;
  double respawn_max_delay_s = 30.0;
  int respawn_max_failures = 5;
  double respawn_window_s = 10.0;
  std::map<std::string, std::string> env;
  std::string origin;  // file:line:column where it was declared
  std::vector<container::ComponentSpec> components;  // a container's, as its argv passes them
};

struct LaunchDescription {
  std::vector<ProcessSpec> processes;  // in start order
};

// Parses `path`; `args` are name:=value overrides of the file's declared args.
// @throws LaunchError("file:line:column: message").
LaunchDescription parse_launch_file(const std::string& path, const std::map<std::string, std::string>& args = {});

// Splits "name:=value" command-line arguments. @throws LaunchError on other forms.
std::map<std::string, std::string> parse_arg_overrides(const std::vector<std::string>& items);

}  // namespace exg::launch
