// exg service list|type|call: services are a request and a reply topic
// (<name>/request, <name>/reply, as runtime/dds/service.hpp makes them); these
// commands find them in discovery and call any of them with YAML.
#include <unistd.h>

#include <iostream>
#include <thread>

#include "runtime/dds/error.hpp"
#include "runtime/dds/qos.hpp"
#include "runtime/dds/service.hpp"
#include "tools/exg/cli_common.hpp"

namespace exg::cli {

namespace {

using namespace std::chrono;

struct ServiceOptions {
  std::string name, value = "{}";
  double wait_s = 1.5, timeout_s = 5.0;
};

// Every service discovery shows, with its request type; served: a server reads it.
struct ServiceInfo {
  std::string request_type, reply_type;
  bool served = false;
};

std::map<std::string, ServiceInfo> services(const ServiceOptions& o) {
  std::map<std::string, ServiceInfo> out;
  const auto topics = settled_graph(milliseconds(static_cast<int64_t>(o.wait_s * 1000)))->topics();
  for (const auto& [name, t] : topics) {
    if (!name.ends_with("/request") || t.types.empty()) continue;
    const std::string service = name.substr(0, name.size() - 8);
    auto& info = out[service];
    info.request_type = t.types.front();
    info.served = !t.readers.empty();
    if (auto r = topics.find(dds::reply_topic(service)); r != topics.end() && !r->second.types.empty())
      info.reply_type = r->second.types.front();
  }
  return out;
}

// "exg::msg::GetStateRequest" -> "exg::msg::GetState"
std::string service_type(const ServiceInfo& s) {
  const std::string& t = s.request_type;
  return t.ends_with("Request") ? t.substr(0, t.size() - 7) : t;
}

const ServiceInfo& find_service(const std::map<std::string, ServiceInfo>& all, const std::string& name) {
  const auto it = all.find(name);
  if (it == all.end()) throw CliError("no service '" + name + "' (see `exg service list`)");
  return it->second;
}

void call(const ServiceOptions& o) {
  const auto all = services(o);
  const ServiceInfo& s = find_service(all, o.name);
  const msg::TypeInfo* req_type = msg::find_type(s.request_type);
  const msg::TypeInfo* rep_type = msg::find_type(s.reply_type);
  if (!req_type || !rep_type) throw CliError("service '" + o.name + "' is not of exgrasp types (" + s.request_type + ")");
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::ParserException& e) {
    throw CliError("request is not valid YAML: " + e.msg);
  }
  if (!value || value.IsNull()) value = YAML::Node(YAML::NodeType::Map);
  const std::string client = "exg service call (pid " + std::to_string(getpid()) + ")";
  value["id"]["client"] = client;
  value["id"]["seq"] = 1;
  auto& pp = *participant();
  // As dds::Client makes them: requests reliable and volatile, replies kept for a
  // late reader (the reader is made first all the same).
  dds::Qos reply_qos(dds::QosProfile::state);
  dds_qset_history(reply_qos.get(), DDS_HISTORY_KEEP_LAST, 16);
  const dds_entity_t replies = dds::check(
      dds_create_reader(pp.handle(), pp.topic(dds::reply_topic(o.name), rep_type->descriptor), reply_qos.get(), nullptr),
      "creating reply reader");
  const dds_entity_t requests = dds::check(dds_create_writer(pp.handle(), pp.topic(dds::request_topic(o.name), req_type->descriptor),
                                                             dds::Qos(dds::QosProfile::command).get(), nullptr),
                                           "creating request writer");
  const auto deadline = steady_clock::now() + milliseconds(static_cast<int64_t>(o.timeout_s * 1000));
  for (dds_publication_matched_status_t st{}; dds_get_publication_matched_status(requests, &st), st.current_count == 0;) {
    if (steady_clock::now() >= deadline) throw CliError("no server for service '" + o.name + "' matched in time");
    std::this_thread::sleep_for(milliseconds(10));
  }
  try {
    dds::check(req_type->write_yaml(requests, value), "writing the request");
  } catch (const std::runtime_error& e) {
    throw CliError(std::string("cannot send the request: ") + e.what());
  }
  while (steady_clock::now() < deadline) {
    void* samples[8] = {};
    dds_sample_info_t infos[8];
    const dds_return_t n = dds_take(replies, samples, infos, 8, 8);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      YAML::Node rep = rep_type->to_yaml(samples[i]);
      if (rep["id"]["client"].as<std::string>("") != client) continue;
      rep.remove("id");
      std::cout << to_text(rep, 32) << "\n";
      dds_return_loan(replies, samples, n);
      dds_delete(requests);
      dds_delete(replies);
      return;
    }
    if (n > 0) dds_return_loan(replies, samples, n);
    std::this_thread::sleep_for(milliseconds(10));
  }
  throw CliError("service '" + o.name + "' did not answer within " + std::to_string(o.timeout_s) + " s");
}

}  // namespace

void add_service_commands(CLI::App& app) {
  auto o = std::make_shared<ServiceOptions>();
  auto* s = app.add_subcommand("service", "list, inspect and call services (request/reply topic pairs)");
  s->require_subcommand(1);
  auto* list = s->add_subcommand("list", "every service discovery shows");
  list->add_option("--wait", o->wait_s, "most seconds to wait for discovery to settle")->capture_default_str()->check(non_negative());
  list->callback([o] {
    for (const auto& [name, info] : services(*o))
      std::cout << name << " [" << service_type(info) << "]" << (info.served ? "" : " (no server)") << "\n";
  });
  auto* type = s->add_subcommand("type", "the type of a service");
  type->add_option("name", o->name, "service name, e.g. exg/talker/get_state")->required();
  type->callback([o] { std::cout << service_type(find_service(services(*o), o->name)) << "\n"; });
  auto* c = s->add_subcommand("call", "call a service with a request given as YAML and print the reply");
  c->add_option("name", o->name, "service name, e.g. exg/talker/get_state")->required();
  c->add_option("request", o->value, "request as YAML (missing fields are zero)")->capture_default_str();
  c->add_option("--timeout", o->timeout_s, "seconds to wait for the reply")->capture_default_str()->check(positive());
  c->callback([o] { call(*o); });
}

}  // namespace exg::cli
