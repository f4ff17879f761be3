// exg bag record|info|play: MCAP recordings of the system's topics (runtime/bag).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <map>

#include <spdlog/spdlog.h>

#include "runtime/bag/mcap_reader.hpp"
#include "runtime/bag/player.hpp"
#include "runtime/bag/recorder.hpp"
#include "tools/exg/cli_common.hpp"

namespace exg::cli {

namespace {

using namespace std::chrono;

struct BagOptions {
  bool all = false;
  std::vector<std::string> topics;
  std::string output;
  std::string file;
  double duration_s = 0;
  double max_size_mb = 0;
  std::string compression = "zstd";
  double rate = 1.0;
  bool loop = false;
  double start_offset_s = 0;
  double wait_s = 1.0;
};

void warn(const std::string& what) { std::cerr << "warning: " << what << std::endl; }

std::string mebibytes(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f MiB", bytes / (1 << 20));
  return buf;
}

// rosbag2's default name: exg_bag_YYYY_MM_DD-HH_MM_SS.mcap in the working directory.
std::string default_output() {
  const std::time_t now = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "exg_bag_%Y_%m_%d-%H_%M_%S.mcap", std::localtime(&now));
  return buf;
}

void record(const BagOptions& o) {
  if (!o.all && o.topics.empty()) throw CliError("name the topics to record, or -a for all of them");
  const std::string path = o.output.empty() ? default_output() : o.output;
  bag::McapWriterOptions wo;
  wo.compression = o.compression == "none" ? "" : o.compression;
  bag::McapWriter out(path, wo);
  install_interrupt_handler();
  dds::stop_announcing_topics();  // it makes topics while discovery is busy (participant.hpp)
  bag::Recorder recorder(*participant(), out, {o.all, o.topics}, warn);
  std::cerr << "recording to " << path << (o.all ? " (every topic)" : "") << "; Ctrl-C stops" << std::endl;
  const auto start = steady_clock::now();
  auto next_progress = start + seconds(1);
  std::size_t known = 0;
  const bool tty = isatty(STDERR_FILENO);
  const auto max_bytes = static_cast<uint64_t>(o.max_size_mb * (1 << 20));
  std::string why = "interrupted";
  while (true) {
    if (interrupted()) break;
    if (o.duration_s > 0 && steady_clock::now() - start >= duration<double>(o.duration_s)) {
      why = "duration reached";
      break;
    }
    if (max_bytes > 0 && out.size() >= max_bytes) {
      why = "size limit reached";
      break;
    }
    recorder.spin_once(milliseconds(100));
    // Said once the new topics' writers are matched: from then on nothing is missed.
    const auto topics = recorder.recording();
    if (topics.size() != known && recorder.matched()) {
      known = topics.size();
      if (tty) std::cerr << "\r\033[K";
      std::cerr << "recording " << known << " topic(s)" << std::endl;
    }
    if (tty && steady_clock::now() >= next_progress) {
      next_progress += seconds(1);
      std::cerr << "\r\033[K" << out.message_count() << " messages, " << mebibytes(static_cast<double>(out.size()))
                << std::flush;
    }
  }
  if (tty) std::cerr << "\r\033[K";
  for (const auto& t : recorder.missing()) warn("'" + t + "' never appeared, so it was not recorded");
  out.close();
  std::cerr << why << ": " << out.message_count() << " messages on " << recorder.recording().size()
            << " topic(s), " << mebibytes(static_cast<double>(out.size())) << ", in " << path << std::endl;
}

std::string wall_time(uint64_t ns) {
  const std::time_t s = static_cast<std::time_t>(ns / 1000000000);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", std::localtime(&s));
  char ms[8];
  std::snprintf(ms, sizeof ms, ".%03u", static_cast<unsigned>(ns / 1000000 % 1000));
  return std::string(buf) + ms;
}

void info(const BagOptions& o) {
  bag::McapReader file(o.file);
  struct Count {
    uint64_t n = 0, first = 0, last = 0, bytes = 0;
  };
  std::map<uint16_t, Count> counts;
  uint64_t first = 0, last = 0, total = 0;
  file.read([&](const bag::McapMessage& m) {
    Count& c = counts[m.channel_id];
    if (c.n == 0) c.first = m.log_time;
    c.last = m.log_time;
    ++c.n;
    c.bytes += m.data.size();
    if (total == 0 || m.log_time < first) first = m.log_time;
    last = std::max(last, m.log_time);
    ++total;
    return true;
  });
  const double span = total ? (last - first) * 1e-9 : 0;
  std::string compression;
  for (const auto& [name, n] : file.compressions()) compression += (compression.empty() ? "" : ", ") + name;
  std::cout << "file:        " << o.file << "\n"
            << "size:        " << mebibytes(static_cast<double>(file.file_size())) << "\n"
            << "duration:    " << std::fixed << std::setprecision(3) << span << " s\n";
  if (total) std::cout << "start:       " << wall_time(first) << "\nend:         " << wall_time(last) << "\n";
  std::cout << "messages:    " << total << "\n"
            << "chunks:      " << file.chunks() << (compression.empty() ? "" : " (" + compression + ")") << "\n"
            << "closed:      "
            << (file.complete() ? "yes"
                                : "no: the recorder did not finish it; this is everything up to its last complete chunk")
            << "\n"
            << "topics:\n";
  std::size_t width = 0;
  for (const auto& [id, ch] : file.channels()) width = std::max(width, ch.topic.size());
  for (const auto& [id, ch] : file.channels()) {
    const Count c = counts[id];
    const auto schema = file.schemas().find(ch.schema_id);
    const double rate = c.n > 1 && c.last > c.first ? (c.n - 1) / ((c.last - c.first) * 1e-9) : 0;
    std::cout << "  " << std::left << std::setw(static_cast<int>(width)) << ch.topic << "  "
              << (schema == file.schemas().end() ? "(no schema)" : schema->second.name) << "  " << c.n << " msgs  "
              << std::setprecision(1) << rate << " Hz  " << mebibytes(static_cast<double>(c.bytes))
              << (ch.metadata.count("ground_truth") ? "  (ground truth: for the evaluator only)" : "") << "\n";
  }
}

void play(const BagOptions& o) {
  bag::McapReader file(o.file);
  install_interrupt_handler();
  bag::PlayOptions po;
  po.rate = o.rate;
  po.topics = o.topics;
  po.start_offset_s = o.start_offset_s;
  po.wait_for_readers = milliseconds(static_cast<int64_t>(o.wait_s * 1000));
  bag::Player player(*participant(), file, po, warn);
  if (player.topics().empty()) throw CliError("nothing in '" + o.file + "' can be played");
  std::cerr << "playing " << player.topics().size() << " topic(s), " << std::fixed << std::setprecision(1)
            << player.duration_ns() * 1e-9 / o.rate << " s at " << o.rate << "x" << (o.loop ? ", looping" : "")
            << "; Ctrl-C stops" << std::endl;
  std::size_t published = 0;
  do {
    const std::size_t once = player.play([] { return interrupted(); });
    published += once;
    if (once == 0 && !interrupted()) {
      warn("nothing to publish" + std::string(o.start_offset_s > 0 ? " after --start-offset" : ""));
      break;
    }
  } while (o.loop && !interrupted());
  std::cerr << "published " << published << " messages" << std::endl;
}

}  // namespace

void add_bag_commands(CLI::App& app) {
  auto o = std::make_shared<BagOptions>();
  auto* bag = app.add_subcommand("bag", "record topics to MCAP files, inspect them and play them back");
  bag->require_subcommand(1);

  auto* r = bag->add_subcommand("record", "record topics (their CDR as received, IDL schemas) into an MCAP file");
  r->add_flag("-a,--all", o->all, "every topic discovery finds, request/reply topics of services included");
  r->add_option("topics", o->topics, "topics to record");
  r->add_option("-o,--output", o->output, "the file (default: exg_bag_<date>-<time>.mcap here)");
  r->add_option("--duration", o->duration_s, "stop after this many seconds (0: at Ctrl-C)")->check(non_negative());
  r->add_option("--max-size", o->max_size_mb, "stop when the file reaches this many MiB (0: no limit)")
      ->check(non_negative());
  r->add_option("--compression", o->compression, "chunk compression")
      ->capture_default_str()
      ->check(CLI::IsMember({"zstd", "none"}));
  r->callback([o] { record(*o); });

  auto* i = bag->add_subcommand("info", "what a recording holds: duration, size, compression, topics");
  i->add_option("file", o->file, "an MCAP file")->required()->check(CLI::ExistingFile);
  i->callback([o] { info(*o); });

  auto* p = bag->add_subcommand("play", "publish a recording again, with its timing and QoS");
  p->add_option("file", o->file, "an MCAP file")->required()->check(CLI::ExistingFile);
  p->add_option("-r,--rate", o->rate, "speed (2: twice as fast)")->capture_default_str()->check(positive());
  p->add_flag("-l,--loop", o->loop, "start again at the end, until Ctrl-C");
  p->add_option("--topics", o->topics, "only these topics");
  p->add_option("--start-offset", o->start_offset_s, "skip this many seconds of the start")->check(non_negative());
  p->add_option("--wait", o->wait_s, "most seconds to wait for subscribers before the first message")
      ->capture_default_str()
      ->check(non_negative());
  p->callback([o] { play(*o); });
}

}  // namespace exg::cli
