#include "tools/exg/cli_common.hpp"

#include <fstream>

#include <atomic>
#include <csignal>

namespace exg::cli {

namespace {
std::atomic<bool> g_interrupted{false};

YAML::Node shorten(const YAML::Node& n, std::size_t max_array) {
  if (n.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (const auto& e : n) {
      if (max_array && i == max_array) {
        out.push_back("... " + std::to_string(n.size() - max_array) + " more (use --full)");
        break;
      }
      out.push_back(shorten(e, max_array));
      ++i;
    }
    return out;
  }
  if (n.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    for (const auto& kv : n) out[kv.first] = shorten(kv.second, max_array);
    return out;
  }
  return n;
}
}  // namespace

std::shared_ptr<dds::Participant> participant() {
  static auto p = std::make_shared<dds::Participant>("exg/cli");
  return p;
}

const msg::TypeInfo& topic_type(graph::Graph& g, const std::string& topic, std::chrono::milliseconds wait) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  while (true) {
    g.wait(std::chrono::milliseconds(100));
    auto topics = g.topics();
    auto it = topics.find(topic);
    if (it != topics.end() && !it->second.types.empty()) {
      const std::string& type = it->second.types.front();
      const msg::TypeInfo* info = msg::find_type(type);
      if (!info)
        throw CliError("topic '" + topic + "' has type '" + type +
                       "', which is not an exgrasp type (exg topic echo/pub/hz/bw know the types in idl/)");
      return *info;
    }
    if (std::chrono::steady_clock::now() >= deadline)
      throw CliError("topic '" + topic + "' not found (no writer or reader discovered within " +
                     std::to_string(wait.count()) + " ms; see `exg topic list`)");
  }
}

dds_qos_t* matching_reader_qos(graph::Graph& g, const std::string& topic, int depth) {
  bool all_reliable = true, all_durable = true, any_writer = false;
  auto topics = g.topics();  // a copy: the loop below must not outlive it
  for (const auto& w : topics[topic].writers) {
    any_writer = true;
    all_reliable = all_reliable && w.qos.reliable();
    all_durable = all_durable && w.qos.transient_local();
  }
  dds_qos_t* q = dds_create_qos();
  // A reliable reader does not match a best-effort writer, nor a durable reader a
  // volatile one: ask for the most every writer offers.
  dds_qset_reliability(q, any_writer && all_reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_durability(q, any_writer && all_durable ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

std::string to_text(const YAML::Node& n, std::size_t max_array) {
  YAML::Emitter e;
  e << shorten(n, max_array);
  return e.c_str();
}

bool interrupted() { return g_interrupted.load(); }

void install_interrupt_handler() {
  struct sigaction sa {};
  sa.sa_handler = [](int) { g_interrupted = true; };
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string out, arg;
  while (std::getline(in, arg, '\0')) {
    if (!out.empty()) out += ' ';
    out += arg.find_first_of(" '\"") == std::string::npos ? arg : "'" + arg + "'";
  }
  return out;
}

}  // namespace exg::cli
