// exg security: DDS Security keystores and enclaves, as ROS 2's `ros2 security`:
//   create-keystore DIR            the identity and permissions CAs, the signed governance
//   create-enclave DIR [NAME] ...  an identity and the permissions it is granted
//   list DIR                       the enclaves, and whether each would be accepted now
// With EXG_SECURITY=DIR every exgrasp process joins as its enclave (a container as its
// name, the exg command line as "cli"; EXG_ENCLAVE overrides).
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "runtime/launch/interfaces.hpp"
#include "runtime/security/keystore.hpp"
#include "tools/exg/cli_common.hpp"

namespace exg::cli {

namespace {

struct EnclaveOptions {
  std::string dir, name, launch, valid_from;
  std::vector<std::string> launch_args, publish, subscribe;
  bool all_topics = false;
  int days = 3650;
};

security::Validity validity(int days, const std::string& from) {
  if (from.empty()) return security::validity_for(days);
  std::tm tm{};
  std::istringstream in(from);
  in >> std::get_time(&tm, "%Y-%m-%d");
  if (in.fail()) throw CliError("--valid-from '" + from + "' is not a date YYYY-MM-DD");
  return security::validity_for(days, timegm(&tm));
}

// Says what the enclave may do, and that it replaced one (another launch file's
// container of the same name, say).
void create(const std::string& dir, const std::string& name, const security::Grants& g, const security::Validity& v) {
  const bool replaced = std::filesystem::exists(std::filesystem::path(dir) / "enclaves" / name / "cert.pem");
  security::create_enclave(dir, name, g, v);
  std::cout << (replaced ? "replaced " : "") << "enclave '" << name << "': publishes " << g.publish.size()
            << " topic(s), subscribes " << g.subscribe.size() << " (" << dir << "/enclaves/" << name << ")\n";
}

void create_enclaves(const EnclaveOptions& o) {
  const int sources = !o.launch.empty() + o.all_topics + (!o.publish.empty() || !o.subscribe.empty());
  if (sources != 1)
    throw CliError("say what the enclave may use, one way: --launch FILE (what its components declare), "
                   "--publish/--subscribe TOPIC (those), or --all-topics (an operator's: the exg command line)");
  const security::Validity v = validity(o.days, o.valid_from);
  if (o.launch.empty()) {
    if (o.name.empty()) throw CliError("an enclave NAME is needed without --launch");
    security::Grants g;
    if (o.all_topics) g = {{"*"}, {"*"}};
    g.publish.insert(o.publish.begin(), o.publish.end());
    g.subscribe.insert(o.subscribe.begin(), o.subscribe.end());
    create(o.dir, o.name, g, v);
    return;
  }
  const auto containers =
      launch::container_interfaces(launch::parse_launch_file(o.launch, launch::parse_arg_overrides(o.launch_args)));
  std::string names;
  for (const auto& [container, interfaces] : containers) {
    names += (names.empty() ? "" : ", ") + container;
    if (!o.name.empty() && container != o.name) continue;
    const security::Grants g{interfaces.publish, interfaces.subscribe};
    create(o.dir, container, g, v);
  }
  if (!o.name.empty() && !containers.count(o.name))
    throw CliError(o.launch + " starts no container '" + o.name + "' (it starts: " + names + ")");
}

}  // namespace

void add_security_commands(CLI::App& app) {
  auto* sec = app.add_subcommand("security", "DDS Security: keystores, enclaves and their permissions "
                                             "(EXG_SECURITY=DIR turns it on for every exgrasp process)");
  sec->require_subcommand(1);

  auto ks = std::make_shared<EnclaveOptions>();
  auto* create_ks = sec->add_subcommand("create-keystore", "make a keystore: identity CA, permissions CA, signed governance");
  create_ks->add_option("DIR", ks->dir, "the keystore's directory (made if missing)")->required();
  create_ks->add_option("--days", ks->days, "days the CAs are valid")->capture_default_str()->check(CLI::PositiveNumber);
  create_ks->callback([ks] {
    security::create_keystore(ks->dir, security::validity_for(ks->days));
    std::cout << "keystore " << ks->dir << ": identity CA, permissions CA, governance (every topic encrypted, "
              << "no participant without an identity)\n"
              << "next: exg security create-enclave " << ks->dir << " --launch bringup/demo.yaml, and "
              << "exg security create-enclave " << ks->dir << " cli --all-topics\n";
  });

  auto en = std::make_shared<EnclaveOptions>();
  auto* create_en = sec->add_subcommand(
      "create-enclave",
      "make enclave NAME (an identity certificate and signed permissions); with --launch, every container of the "
      "file (or the one named NAME) gets the topics its components declare, and nothing else");
  create_en->add_option("DIR", en->dir, "the keystore")->required();
  create_en->add_option("NAME", en->name, "the enclave: a container's name, 'cli' for the exg command line, or the "
                                          "participant name without exg/ (EXG_ENCLAVE overrides)");
  create_en->add_option("--launch", en->launch, "a launch file: grant each container what its components declare")
      ->check(CLI::ExistingFile);
  create_en->add_option("--launch-arg", en->launch_args, "a launch argument, NAME:=VALUE (repeatable)");
  create_en->add_option("--publish", en->publish, "a topic (or fnmatch pattern) it may publish (repeatable)");
  create_en->add_option("--subscribe", en->subscribe, "a topic (or fnmatch pattern) it may subscribe (repeatable)");
  create_en->add_flag("--all-topics", en->all_topics, "it may publish and subscribe every topic (an operator's)");
  create_en->add_option("--days", en->days, "days the identity and permissions are valid")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  create_en->add_option("--valid-from", en->valid_from, "the first day they are valid, YYYY-MM-DD (default: now)");
  create_en->callback([en] {
    unsetenv("EXG_SECURITY");  // constructing the components to ask their topics needs no keystore
    create_enclaves(*en);
  });

  auto dir = std::make_shared<std::string>();
  auto* list = sec->add_subcommand("list", "the enclaves of a keystore and whether each would be accepted now");
  list->add_option("DIR", *dir, "the keystore")->required()->check(CLI::ExistingDirectory);
  list->callback([dir] {
    int bad = 0;
    for (const auto& name : security::list_enclaves(*dir)) {
      const std::string why = security::enclave_problem(*dir, name, std::time(nullptr));
      std::cout << name << ": " << (why.empty() ? "ok" : why) << "\n";
      bad += !why.empty();
    }
    if (bad) throw CliError(std::to_string(bad) + " enclave(s) would be refused");
  });
}

}  // namespace exg::cli
