// exg doctor: what is wrong on the domain, as far as discovery and the components'
// own answers can tell. Each check prints "ok" or its problems; exit 1 if any.
#include <ctime>
#include <fstream>
#include <iostream>
#include <regex>

#include "runtime/dds/service.hpp"
#include "runtime/dds/shared_memory.hpp"
#include "runtime/security/keystore.hpp"
#include "tools/exg/cli_common.hpp"

namespace exg::cli {

namespace {

using namespace std::chrono;

// MaxAutoParticipantIndex of the Cyclone configuration in use, and its file.
std::pair<int, std::string> participant_limit() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  std::string path = uri ? uri : "";
  path = path.substr(0, path.find(','));  // a file, then fragments (EXG_PEERS' peers)
  if (path.rfind("file://", 0) == 0) path = path.substr(7);
  std::ifstream in(path);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::smatch m;
  static const std::regex re(R"(<MaxAutoParticipantIndex>\s*(\d+)\s*</MaxAutoParticipantIndex>)");
  if (std::regex_search(text, m, re)) return {std::stoi(m[1]) + 1, path};
  return {10, path.empty() ? "Cyclone's default" : path + " (not set there: Cyclone's default)"};
}

std::string who(const graph::EndpointInfo& e) {
  return e.participant_name.empty() ? e.participant_guid : e.participant_name;
}

int doctor(double wait_s) {
  const auto graph = settled_graph(milliseconds(static_cast<int64_t>(wait_s * 1000)));
  int problems = 0;
  const auto problem = [&](const std::string& what) {
    std::cout << "  problem: " << what << "\n";
    ++problems;
  };

  const auto participants = graph->participants();
  const char* uri = std::getenv("CYCLONEDDS_URI");
  std::cout << "configuration: " << (uri ? uri : "Cyclone's default") << "\n";
  if (const char* keystore = std::getenv("EXG_SECURITY"); keystore && *keystore) {
    std::cout << "security: on, as enclave '" << participant()->enclave() << "' of keystore " << keystore << "\n";
    for (const auto& name : security::list_enclaves(keystore))  // a process that would not start
      if (const std::string why = security::enclave_problem(keystore, name, std::time(nullptr)); !why.empty())
        problem(why);
  } else {
    std::cout << "security: off (EXG_SECURITY is not set: any participant on the domain reads and writes every "
                 "topic)\n";
  }
  if (dds::shared_memory_on())
    std::cout << "shared memory: on (EXG_SHM=1, iox-roudi running): keep-last topics between processes here\n";
  else if (!dds::shared_memory_why_off().empty())
    std::cout << "shared memory: off: " << dds::shared_memory_why_off() << "\n";
  else
    std::cout << "shared memory: off (EXG_SHM is not set)\n";
  const auto [limit, from] = participant_limit();
  const std::size_t count = participants.size() + 1;  // and this one
  std::cout << "participants on domain " << participant()->domain() << ": " << count << " of at most " << limit
            << " (MaxAutoParticipantIndex, " << from << ")\n";
  if (count + 2 > static_cast<std::size_t>(limit))
    problem("within 2 of the limit: the next processes cannot join (raise MaxAutoParticipantIndex)");

  const auto topics = graph->topics();
  std::cout << "topics: " << topics.size() << "\n";
  for (const auto& [name, t] : topics) {
    if (t.types.size() > 1) {
      std::string types;
      for (const auto& ty : t.types) types += (types.empty() ? "" : ", ") + ty;
      problem(name + " has " + std::to_string(t.types.size()) + " types (" + types + "): they never match");
    }
    // A reader asks, a writer offers: reliable and transient-local readers need writers
    // that offer as much (the request/offer rule of DDS QoS).
    for (const auto& r : t.readers)
      for (const auto& w : t.writers) {
        if (r.type != w.type) continue;
        if (r.qos.reliable() && !w.qos.reliable())
          problem(name + ": reliable reader of " + who(r) + " cannot match best-effort writer of " + who(w));
        if (r.qos.transient_local() && !w.qos.transient_local())
          problem(name + ": transient-local reader of " + who(r) + " cannot match volatile writer of " + who(w));
      }
  }

  std::vector<std::string> components;
  const std::string suffix = "/change_state/request";
  for (const auto& [name, t] : topics)
    if (name.rfind("exg/", 0) == 0 && name.ends_with(suffix) && !t.readers.empty())
      components.push_back(name.substr(4, name.size() - suffix.size() - 4));
  std::cout << "components: " << components.size() << "\n";
  for (const auto& c : components) {
    dds::Client<msg::GetStateRequest, msg::GetStateReply> client(*participant(), "exg/" + c + "/get_state");
    try {
      client.call({}, seconds(2));
    } catch (const std::exception& e) {
      problem(c + " does not answer get_state: " + e.what());
    }
  }
  std::cout << (problems ? std::to_string(problems) + (problems == 1 ? " problem" : " problems") : "no problems") << "\n";
  return problems;
}

}  // namespace

void add_doctor_command(CLI::App& app) {
  auto wait_s = std::make_shared<double>(1.5);
  auto* d = app.add_subcommand("doctor",
                               "check the domain: participants against Cyclone's limit, topics with two types, QoS "
                               "that cannot match, components that do not answer; exit 1 on any problem");
  d->add_option("--wait", *wait_s, "most seconds to wait for discovery to settle")->capture_default_str()->check(non_negative());
  d->callback([wait_s] {
    if (doctor(*wait_s) > 0) throw CliError("exg doctor found problems");
  });
}

}  // namespace exg::cli
