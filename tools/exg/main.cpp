// exg — the exgrasp command line: topics, components, lifecycle, parameters, launch.
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <vector>

#include <dds/version.h>
#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include "runtime/dds/error.hpp"
#include "runtime/dds/participant.hpp"
#include "runtime/dds/service.hpp"
#include "tools/exg/cli_common.hpp"

namespace {

// `exg train ...` runs exg_train, the binary beside this one: only training needs
// libtorch, which every other exg command would otherwise load.
int exec_beside(const char* binary, int argc, char** argv) {
  const auto path = std::filesystem::read_symlink("/proc/self/exe").parent_path() / binary;
  std::vector<char*> args{const_cast<char*>(binary)};
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(path.c_str(), args.data());
  std::cerr << "error: cannot run " << path.string() << ": " << std::strerror(errno) << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "train") == 0) return exec_beside("exg_train", argc - 1, argv + 1);
  // Under EXG_SECURITY this process joins as EXG_ENCLAVE or "cli"; the processes it
  // launches are their own enclaves, so EXG_ENCLAVE is not passed on to them.
  const char* enclave = std::getenv("EXG_ENCLAVE");
  exg::dds::set_process_enclave(enclave && *enclave ? enclave : "cli");
  unsetenv("EXG_ENCLAVE");
  CLI::App app{"exg: inspect and drive a running exgrasp system over DDS.\n"
               "The DDS domain is EXG_DOMAIN (default 0); CYCLONEDDS_URI defaults to bringup/cyclonedds.xml;\n"
               "EXG_SECURITY=DIR joins with DDS Security (exg security --help)."};
  app.require_subcommand(1);
  const int mj = mj_version();  // 222 for 2.2.2
  app.set_version_flag("--version", "exg " EXG_VERSION " (Cyclone DDS " DDS_VERSION ", MuJoCo " + std::to_string(mj / 100) +
                                        "." + std::to_string(mj / 10 % 10) + "." + std::to_string(mj % 10) + ")\n");
  exg::cli::add_topic_commands(app);
  exg::cli::add_system_commands(app);
  exg::cli::add_sim_commands(app);
  exg::cli::add_eval_commands(app);
  exg::cli::add_report_commands(app);
  exg::cli::add_doctor_command(app);
  exg::cli::add_service_commands(app);
  exg::cli::add_bag_commands(app);
  exg::cli::add_view_command(app);
  exg::cli::add_security_commands(app);
  app.add_subcommand("train", "train reposer_learned's TD3 policy (exg_train; see exg train --help)");
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  try {
    exg::cli::check_subcommands(app, argc, argv);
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
