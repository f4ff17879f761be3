// exg — the exgrasp command line: topics, components, lifecycle, parameters, launch.
#include <iostream>

#include <spdlog/spdlog.h>

#include "runtime/dds/error.hpp"
#include "runtime/dds/service.hpp"
#include "tools/exg/cli_common.hpp"

int main(int argc, char** argv) {
  CLI::App app{"exg: inspect and drive a running exgrasp system over DDS.\n"
               "The DDS domain is EXG_DOMAIN (default 0); CYCLONEDDS_URI defaults to bringup/cyclonedds.xml."};
  app.require_subcommand(1);
  exg::cli::add_topic_commands(app);
  exg::cli::add_system_commands(app);
  exg::cli::add_sim_commands(app);
  exg::cli::add_eval_commands(app);
  exg::cli::add_report_commands(app);
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const exg::cli::CliError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const exg::dds::ServiceError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
