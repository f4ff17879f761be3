#include "tools/exg/cli_common.hpp"

#include <algorithm>
#include <fstream>

#include <spdlog/fmt/fmt.h>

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

std::unique_ptr<graph::Graph> settled_graph(std::chrono::milliseconds limit) {
  auto g = std::make_unique<graph::Graph>(*participant());
  if (!g->settle(limit) && g->participants().empty())
    throw CliError("no participants on domain " + std::to_string(participant()->domain()) + " (waited " +
                   fmt::format("{:.1f}", limit.count() / 1e3) +
                   " s; is a system running? EXG_DOMAIN chooses the domain, --wait the wait)");
  return g;
}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

void check_subcommands(const CLI::App& app, int argc, char** argv) {
  const CLI::App* at = &app;
  std::string path = at->get_name().empty() ? "exg" : at->get_name();
  const auto names_of = [](const std::vector<const CLI::App*>& subs) {
    std::string names;
    for (const auto* sub : subs) names += (names.empty() ? "" : ", ") + sub->get_name();
    return names;
  };
  for (int i = 1;; ++i) {
    const auto subs = at->get_subcommands([](const CLI::App*) { return true; });
    if (subs.empty() || at->get_require_subcommand_min() == 0) return;  // what follows are its arguments
    if (i == argc) throw CliError("'" + path + "' needs a command: " + names_of(subs) + " (see " + path + " --help)");
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return;  // options (and --help) are CLI11's
    const CLI::App* next = nullptr;
    for (const auto* sub : subs)
      if (sub->check_name(word)) next = sub;
    if (!next) {
      std::string close;
      for (const auto* sub : subs)
        if (edit_distance(word, sub->get_name()) <= 2) close = sub->get_name();
      throw CliError("unknown command '" + word + "' for '" + path + "'" +
                     (close.empty() ? "" : " (did you mean '" + close + "'?)") + "; commands: " + names_of(subs));
    }
    at = next;
    path += " " + at->get_name();
  }
}

namespace {
CLI::Validator number_check(bool strict) {
  return CLI::Validator(
      [strict](std::string& text) -> std::string {
        double x = 0;
        if (!CLI::detail::lexical_cast(text, x)) return "expected a number, got '" + text + "'";
        if (strict ? !(x > 0) : !(x >= 0)) return std::string(strict ? "must be more than 0" : "must be 0 or more") + ", got " + text;
        return "";
      },
      strict ? "NUMBER > 0" : "NUMBER >= 0");
}
}  // namespace

CLI::Validator non_negative() { return number_check(false); }
CLI::Validator positive() { return number_check(true); }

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
