// Helpers shared by the `exg` subcommands.
#pragma once
#include <chrono>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include "exg/msg/type_registry.hpp"
#include "runtime/dds/participant.hpp"
#include "runtime/graph/graph.hpp"

namespace exg::cli {

// Thrown for user-facing errors; main prints "error: <what>" and exits 1.
struct CliError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::shared_ptr<dds::Participant> participant();

// Waits until discovery has settled (at most `limit`) and returns the graph.
// @throws CliError("no participants on domain N ...") when nothing else is on the domain.
std::unique_ptr<graph::Graph> settled_graph(std::chrono::milliseconds limit);

// Checks that every subcommand named on the command line exists before CLI11 parses
// it: "exg topic lsit" says what it is and which commands there are (CLI11 would say
// only that a subcommand is required). @throws CliError.
void check_subcommands(const CLI::App& app, int argc, char** argv);

// Option checks that say what they want in words ("must be 0 or more, got -1").
CLI::Validator non_negative();
CLI::Validator positive();

// Waits for discovery and returns the type name published or subscribed on `topic`.
// @throws CliError when the topic is unknown or is not an exgrasp type.
const msg::TypeInfo& topic_type(graph::Graph& g, const std::string& topic, std::chrono::milliseconds wait);

// YAML-like text; sequences longer than `max_array` are shortened (0: never).
std::string to_text(const YAML::Node& n, std::size_t max_array);

// This process's command line, as typed (from /proc/self/cmdline).
std::string command_line();

// Set by SIGINT/SIGTERM for commands that run until interrupted.
bool interrupted();
void install_interrupt_handler();

void add_topic_commands(CLI::App& app);
void add_system_commands(CLI::App& app);
void add_sim_commands(CLI::App& app);
void add_eval_commands(CLI::App& app);
void add_report_commands(CLI::App& app);
void add_doctor_command(CLI::App& app);
void add_service_commands(CLI::App& app);
void add_bag_commands(CLI::App& app);
void add_view_command(CLI::App& app);
void add_security_commands(CLI::App& app);

}  // namespace exg::cli
