// exg topic list|info|echo|hz|bw|pub
#include <algorithm>
#include <cmath>
#include <deque>
#include <iostream>
#include <thread>

#include <dds/ddsi/ddsi_serdata.h>

#include "runtime/dds/cdr_take.hpp"
#include "runtime/dds/error.hpp"
#include "runtime/dds/qos.hpp"
#include "runtime/dds/shared_memory.hpp"
#include "tools/exg/cli_common.hpp"

namespace exg::cli {

namespace {

using namespace std::chrono;

struct TopicOptions {
  std::string topic;
  double wait_s = 1.5;
  bool verbose = false;
  bool all = false;
  int count = 0;
  bool full = false;
  double duration_s = 0;
  int window = 100;
  std::string type;
  std::string value;
  double rate_hz = 0;
  int times = 1;
  std::string qos = "command";
  bool once = false;
};

milliseconds wait_of(const TopicOptions& o) { return milliseconds(static_cast<int64_t>(o.wait_s * 1000)); }

void list(const TopicOptions& o) {
  const auto graph = settled_graph(wait_of(o));
  for (const auto& [name, t] : graph->topics()) {
    const bool service = name.ends_with("/request") || name.ends_with("/reply");
    if (service && !o.all) continue;
    if (o.verbose) {
      std::string types;
      for (const auto& ty : t.types) types += (types.empty() ? "" : ", ") + ty;
      std::cout << name << " [" << types << "] " << t.writers.size() << " publisher(s), " << t.readers.size()
                << " subscriber(s)\n";
    } else {
      std::cout << name << "\n";
    }
  }
}

// `exg topic type TOPIC`: the type(s) discovery announces for it.
void type_of(const TopicOptions& o) {
  const auto topics = settled_graph(wait_of(o))->topics();
  const auto it = topics.find(o.topic);
  if (it == topics.end()) throw CliError("topic '" + o.topic + "' not found (see `exg topic list`)");
  for (const auto& t : it->second.types) std::cout << t << "\n";
}

// `exg topic find TYPE`: every topic of that type.
void find(const TopicOptions& o) {
  int found = 0;
  for (const auto& [name, t] : settled_graph(wait_of(o))->topics())
    if (std::find(t.types.begin(), t.types.end(), o.type) != t.types.end()) {
      std::cout << name << "\n";
      ++found;
    }
  if (!found && !msg::find_type(o.type))
    throw CliError("no topic has type '" + o.type + "', and it is not an exgrasp type (see `exg interface list`)");
}

void print_endpoint(const graph::EndpointInfo& e) {
  std::cout << "  - participant: " << (e.participant_name.empty() ? "(unnamed)" : e.participant_name) << " ["
            << e.participant_guid << "]\n"
            << "    endpoint: " << e.guid << "\n"
            << "    qos: " << e.qos.reliability << ", " << e.qos.durability << ", " << e.qos.history << "\n";
}

void info(const TopicOptions& o) {
  auto topics = settled_graph(wait_of(o))->topics();
  auto it = topics.find(o.topic);
  if (it == topics.end()) throw CliError("topic '" + o.topic + "' not found (see `exg topic list`)");
  const auto& t = it->second;
  std::cout << "topic: " << t.name << "\n";
  for (const auto& ty : t.types) std::cout << "type: " << ty << (msg::find_type(ty) ? "" : " (not an exgrasp type)") << "\n";
  std::cout << "publishers: " << t.writers.size() << "\n";
  for (const auto& e : t.writers) print_endpoint(e);
  std::cout << "subscribers: " << t.readers.size() << "\n";
  for (const auto& e : t.readers) print_endpoint(e);
}

// The topic of a type exgrasp does not know (ddsperf's, another program's), made from
// the type information its writer announced in discovery: Cyclone resolves the type
// with XTypes type lookup. Only serialized samples can be taken from it (hz, bw).
dds_entity_t foreign_topic(const std::string& name, milliseconds wait) {
  const dds_entity_t pubs = dds::check(
      dds_create_reader(participant()->handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
      "creating DCPSPublication reader");
  dds_entity_t topic = 0;
  std::string why = "no writer of it announced its type information";
  for (const auto deadline = steady_clock::now() + wait; !topic && steady_clock::now() < deadline;) {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_read(pubs, samples, infos, 16, 16);
    for (dds_return_t i = 0; i < n && !topic; ++i) {
      auto* ep = static_cast<dds_builtintopic_endpoint_t*>(samples[i]);
      if (!infos[i].valid_data || !ep->topic_name || name != ep->topic_name) continue;
      const dds_typeinfo_t* ti = nullptr;
      if (dds_builtintopic_get_endpoint_type_info(ep, &ti) != DDS_RETCODE_OK || !ti) continue;
      const dds_entity_t t = dds_find_topic(DDS_FIND_SCOPE_GLOBAL, participant()->handle(), name.c_str(), ti,
                                            duration_cast<nanoseconds>(wait).count());
      if (t > 0) topic = t;
      else why = std::string("its type could not be resolved: ") + dds_strretcode(t);
    }
    if (n > 0) dds_return_loan(pubs, samples, n);
    if (!topic) std::this_thread::sleep_for(milliseconds(50));
  }
  dds_delete(pubs);
  if (!topic) throw CliError("topic '" + name + "' is of a type exgrasp does not know, and " + why);
  return topic;
}

// A reader on `topic` that matches every discovered writer. `typed`: it must be an
// exgrasp type (samples are decoded); otherwise any type discovery can resolve.
struct RawReader {
  dds_entity_t reader = 0;
  dds_entity_t waitset = 0;
  const msg::TypeInfo* type = nullptr;  // nullptr for a foreign type

  RawReader(const TopicOptions& o, int depth, bool typed = true) {
    graph::Graph g(*participant());
    dds_entity_t topic = 0;
    try {
      type = &topic_type(g, o.topic, wait_of(o));
      topic = participant()->topic(o.topic, type->descriptor);
    } catch (const CliError&) {
      const auto topics = g.topics();
      const auto it = topics.find(o.topic);
      if (typed || it == topics.end() || it->second.types.empty()) throw;
      topic = foreign_topic(o.topic, std::max(wait_of(o), milliseconds(3000)));
    }
    dds_qos_t* q = graph::matching_reader_qos(g, o.topic, depth);
    reader = dds::check(dds_create_reader(participant()->handle(), topic, q, nullptr), "creating reader on " + o.topic);
    dds_delete_qos(q);
    waitset = dds::check(dds_create_waitset(participant()->handle()), "creating waitset");
    const dds_entity_t cond = dds::check(dds_create_readcondition(reader, DDS_ANY_STATE), "creating read condition");
    dds::check(dds_waitset_attach(waitset, cond, 0), "attaching read condition");
  }
  ~RawReader() {
    dds_delete(waitset);
    dds_delete(reader);
  }
  void wait(milliseconds d) const { dds_waitset_wait(waitset, nullptr, 0, duration_cast<nanoseconds>(d).count()); }
};

void echo(const TopicOptions& o) {
  install_interrupt_handler();
  RawReader r(o, 100);
  const auto deadline = steady_clock::now() + milliseconds(static_cast<int64_t>(o.duration_s * 1000));
  int printed = 0;
  while (!interrupted()) {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds::check(dds_take(r.reader, samples, infos, 16, 16), "taking samples");
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      if (o.count && printed >= o.count) break;
      std::cout << to_text(r.type->to_yaml(samples[i]), o.full ? 0 : 32) << "\n---" << std::endl;
      ++printed;
    }
    if (n > 0) dds_return_loan(r.reader, samples, n);
    if (o.count && printed >= o.count) return;
    if (o.duration_s > 0 && steady_clock::now() >= deadline) break;
    r.wait(milliseconds(100));
  }
  if (o.count && printed < o.count) throw CliError("received " + std::to_string(printed) + " of " +
                                                   std::to_string(o.count) + " messages");
}

// `exg topic delay`: arrival time less header.stamp, over a sliding window (as
// ros2 topic delay). Needs a type with a header; the clocks of writer and reader are
// compared, so across hosts they must be synchronised.
void delay(const TopicOptions& o) {
  install_interrupt_handler();
  RawReader r(o, 1000);
  std::deque<double> window;
  const auto start = steady_clock::now();
  auto next_report = start + seconds(1);
  while (!interrupted()) {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds::check(dds_take(r.reader, samples, infos, 16, 16), "taking samples");
    const auto now = system_clock::now().time_since_epoch();
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const YAML::Node stamp = r.type->to_yaml(samples[i])["header"]["stamp"];
      if (!stamp) {
        dds_return_loan(r.reader, samples, n);
        throw CliError("topic '" + o.topic + "' has type " + r.type->name + ", which has no header.stamp to measure from");
      }
      const double sent = stamp["sec"].as<double>() + stamp["nanosec"].as<double>() * 1e-9;
      window.push_back(duration<double>(now).count() - sent);
    }
    if (n > 0) dds_return_loan(r.reader, samples, n);
    while (window.size() > static_cast<std::size_t>(o.window)) window.pop_front();
    if (steady_clock::now() >= next_report) {
      next_report += seconds(1);
      if (window.empty()) {
        std::cout << "no new messages" << std::endl;
      } else {
        double sum = 0;
        for (double d : window) sum += d;
        std::printf("average delay: %.3f s\n\tmin: %.3fs max: %.3fs window: %zu\n", sum / window.size(),
                    *std::min_element(window.begin(), window.end()), *std::max_element(window.begin(), window.end()),
                    window.size());
        std::fflush(stdout);
      }
    }
    if (o.duration_s > 0 && steady_clock::now() - start >= duration<double>(o.duration_s)) return;
    r.wait(milliseconds(20));
  }
}

// Shared by hz and bw: arrival times and serialized sizes over a sliding window.
void measure(const TopicOptions& o, bool bandwidth) {
  install_interrupt_handler();
  RawReader r(o, 1000, /*typed=*/false);  // sizes and times need no type
  std::deque<std::pair<steady_clock::time_point, uint32_t>> window;
  const auto start = steady_clock::now();
  auto next_report = start + seconds(1);
  while (!interrupted()) {
    ddsi_serdata* buf[64];
    dds_sample_info_t infos[64];
    const dds_return_t n = dds_takecdr(r.reader, buf, 64, infos, DDS_ANY_STATE);
    const auto now = steady_clock::now();
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data)  // the size with a payload that came in a shared-memory chunk
        window.emplace_back(now, static_cast<uint32_t>(dds::ReceivedCdr(buf[i]).size()));
      ddsi_serdata_unref(buf[i]);
    }
    while (window.size() > static_cast<std::size_t>(o.window)) window.pop_front();
    if (now >= next_report) {
      next_report += seconds(1);
      if (window.size() < 2) {
        std::cout << "no new messages" << std::endl;
      } else {
        const double span = duration<double>(window.back().first - window.front().first).count();
        if (bandwidth) {
          double bytes = 0, lo = 1e300, hi = 0;
          for (const auto& [t, sz] : window) {
            bytes += sz;
            lo = std::min<double>(lo, sz);
            hi = std::max<double>(hi, sz);
          }
          const double rate = span > 0 ? (bytes - window.front().second) / span : 0;
          std::printf("average: %.2f KB/s\n\tmean: %.0f B min: %.0f B max: %.0f B window: %zu\n", rate / 1024,
                      bytes / window.size(), lo, hi, window.size());
        } else {
          std::vector<double> dt;
          for (std::size_t i = 1; i < window.size(); ++i)
            dt.push_back(duration<double>(window[i].first - window[i - 1].first).count());
          double mean = 0, var = 0;
          for (double d : dt) mean += d;
          mean /= dt.size();
          for (double d : dt) var += (d - mean) * (d - mean);
          std::printf("average rate: %.3f\n\tmin: %.3fs max: %.3fs std dev: %.5fs window: %zu\n", 1.0 / mean,
                      *std::min_element(dt.begin(), dt.end()), *std::max_element(dt.begin(), dt.end()),
                      std::sqrt(var / dt.size()), window.size());
        }
        std::fflush(stdout);
      }
    }
    if (o.duration_s > 0 && now - start >= duration<double>(o.duration_s)) return;
    r.wait(milliseconds(20));
  }
}

void pub(const TopicOptions& o) {
  const msg::TypeInfo* type = msg::find_type(o.type);
  if (!type) {
    std::string known;
    for (const auto& t : msg::all_types()) known += "\n  " + t.name;
    throw CliError("unknown type '" + o.type + "'; exgrasp types:" + known);
  }
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::ParserException& e) {
    throw CliError("value is not valid YAML: line " + std::to_string(e.mark.line + 1) + ", column " +
                   std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  const auto profile = dds::qos_profile_from_string(o.qos);
  if (!profile) throw CliError("--qos must be sensor, state or command");
  // One wait for discovery, for the type check below and the first subscriber after.
  const auto until = steady_clock::now() + wait_of(o);
  {
    // A topic has one type: publishing another would make a second topic of the same
    // name that no reader of the first ever matches.
    graph::Graph g(*participant());
    g.settle(wait_of(o));
    const auto topics = g.topics();
    if (auto it = topics.find(o.topic); it != topics.end() && !it->second.types.empty() &&
                                        std::find(it->second.types.begin(), it->second.types.end(), o.type) ==
                                            it->second.types.end())
      throw CliError("topic '" + o.topic + "' has type " + it->second.types.front() + ", not " + o.type +
                     " (see `exg topic info " + o.topic + "`)");
  }
  dds::Qos qos(*profile);
  dds::keep_keyed_writer_off_shared_memory(qos.get(), type->descriptor);
  const dds_entity_t topic = participant()->topic(o.topic, type->descriptor);
  const dds_entity_t writer =
      dds::check(dds_create_writer(participant()->handle(), topic, qos.get(), nullptr), "creating writer");
  // Give discovery a moment so the first message is not lost to readers not yet matched.
  dds_publication_matched_status_t st{};
  while (steady_clock::now() < until) {
    dds_get_publication_matched_status(writer, &st);
    if (st.current_count > 0) break;
    std::this_thread::sleep_for(milliseconds(10));
  }
  install_interrupt_handler();
  for (int i = 0; (o.times == 0 || i < o.times) && !interrupted(); ++i) {
    try {
      dds::check(type->write_yaml(writer, value), "writing");
    } catch (const std::runtime_error& e) {
      throw CliError(std::string("cannot publish: ") + e.what());
    }
    std::cout << "published #" << i + 1 << " to " << o.topic << std::endl;
    if (o.rate_hz > 0) std::this_thread::sleep_for(duration<double>(1.0 / o.rate_hz));
  }
  // Reliable data must reach the readers before the writer goes away.
  dds_wait_for_acks(writer, DDS_SECS(2));
  dds_delete(writer);
}

// The IDL of `type` ("exg::msg::Chatter") with the types it uses, as idl/ defines them.
void show_interface(const std::string& type) {
  const msg::TypeInfo* info = msg::find_type(type);
  if (!info) throw CliError("unknown type '" + type + "' (see `exg interface list`)");
  std::cout << info->idl << "(exg topic pub takes it as YAML; a missing field is zero)\n";
}

}  // namespace

void add_topic_commands(CLI::App& app) {
  auto o = std::make_shared<TopicOptions>();
  auto* topic = app.add_subcommand("topic", "list, inspect, echo, measure and publish topics");
  topic->require_subcommand(1);
  auto wait_opt = [&](CLI::App* c) {
    c->add_option("--wait", o->wait_s, "most seconds to wait for discovery to settle")
        ->capture_default_str()
        ->check(non_negative());
  };

  auto* l = topic->add_subcommand("list", "topics seen by discovery (also of non-exgrasp DDS processes)");
  l->add_flag("-v,--verbose", o->verbose, "show types and endpoint counts");
  l->add_flag("-a,--all", o->all, "include the request/reply topics of services");
  wait_opt(l);
  l->callback([o] { list(*o); });

  auto* i = topic->add_subcommand("info", "type, publishers and subscribers of a topic, with their QoS");
  i->add_option("topic", o->topic, "topic name")->required();
  wait_opt(i);
  i->callback([o] { info(*o); });

  auto* e = topic->add_subcommand("echo", "print messages of a topic as YAML");
  e->add_option("topic", o->topic, "topic name")->required();
  e->add_option("-n,--count", o->count, "exit after this many messages (0: run until Ctrl-C)")
      ->check(non_negative());
  e->add_flag("--once", o->once, "print one message and exit (--count 1)");
  e->add_flag("--full", o->full, "print long arrays whole");
  e->add_option("--duration", o->duration_s, "stop after this many seconds (0: no limit)")->check(non_negative());
  wait_opt(e);
  e->callback([o] {
    if (o->once) o->count = 1;
    echo(*o);
  });

  auto* ty = topic->add_subcommand("type", "the type of a topic, as discovery announces it");
  ty->add_option("topic", o->topic, "topic name")->required();
  wait_opt(ty);
  ty->callback([o] { type_of(*o); });

  auto* f = topic->add_subcommand("find", "topics of a type");
  f->add_option("type", o->type, "type name, e.g. exg::msg::Chatter")->required();
  wait_opt(f);
  f->callback([o] { find(*o); });

  for (const bool bw : {false, true}) {
    auto* m = topic->add_subcommand(bw ? "bw" : "hz", bw ? "bandwidth of a topic over a window of messages"
                                                         : "publishing rate of a topic over a window of messages");
    m->add_option("topic", o->topic, "topic name")->required();
    m->add_option("-w,--window", o->window, "messages in the window")->capture_default_str()->check(CLI::Range(2, 100000));
    m->add_option("--duration", o->duration_s, "stop after this many seconds (0: run until Ctrl-C)")
        ->check(non_negative());
    wait_opt(m);
    m->callback([o, bw] { measure(*o, bw); });
  }

  auto* d = topic->add_subcommand("delay", "delay from a message's header.stamp to its arrival, over a window");
  d->add_option("topic", o->topic, "topic name")->required();
  d->add_option("-w,--window", o->window, "messages in the window")->capture_default_str()->check(CLI::Range(1, 100000));
  d->add_option("--duration", o->duration_s, "stop after this many seconds (0: run until Ctrl-C)")->check(non_negative());
  wait_opt(d);
  d->callback([o] { delay(*o); });

  auto* p = topic->add_subcommand("pub", "publish a message given as YAML");
  p->add_option("topic", o->topic, "topic name")->required();
  p->add_option("type", o->type, "message type, e.g. exg::msg::Chatter")->required();
  p->add_option("value", o->value, "message as YAML, e.g. '{text: hi, count: 3}' (missing fields are zero)")
      ->default_val("{}");
  p->add_option("-r,--rate", o->rate_hz, "messages per second (with --times; 0: as fast as it can)")
      ->check(non_negative());
  p->add_option("-t,--times", o->times, "how many messages (0: until Ctrl-C)")
      ->capture_default_str()
      ->check(non_negative());
  p->add_option("--qos", o->qos, "sensor, state or command")->capture_default_str();
  p->add_flag("--once", o->once, "publish one message and exit (--times 1)");
  p->add_option("--wait", o->wait_s, "seconds to wait for a subscriber before the first message")
      ->capture_default_str()
      ->check(non_negative());
  p->callback([o] {
    if (o->once) o->times = 1;
    pub(*o);
  });

  // exg interface list|show: the message types of idl/.
  auto* itf = app.add_subcommand("interface", "the message types exgrasp's topics and services carry (idl/)");
  itf->require_subcommand(1);
  itf->add_subcommand("list", "every type in idl/")->callback([] {
    for (const auto& t : msg::all_types()) std::cout << t.name << "\n";
  });
  auto* show = itf->add_subcommand("show", "a type's IDL definition");
  show->add_option("type", o->type, "type name, e.g. exg::msg::Chatter")->required();
  show->callback([o] { show_interface(o->type); });
}

}  // namespace exg::cli
