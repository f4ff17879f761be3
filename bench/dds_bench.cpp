// Round-trip latency and throughput through runtime/dds between two processes, the
// way ddsperf measures them, so bench/dds.sh can run both in the same command:
//   exg_bench_dds pong                    echo every ping (on a component-style Executor)
//   exg_bench_dds ping --size N           send one ping, wait for its echo, repeat; median
//   exg_bench_dds sub                     count what arrives; mean rate from first to last
//   exg_bench_dds pub --size N            publish as fast as flow control allows (batched, as ddsperf)
//   exg_bench_dds cloud-source --rate R   the sim's first cloud, again and again (bench/cloud_cpu.sh)
// --size is the serialized payload as ddsperf counts it (sequence number and length
// included, at least 12). --fixed uses the fixed-size type of that size instead of a
// sequence (12, 65536, 409600 or 4194304), which Cyclone can carry over iceoryx
// shared memory when the configuration enables it. --borrowed makes pong and sub take
// each sample in place (dds::Borrowed, as perception takes clouds): pong writes the
// view it received straight back, sub only looks at it.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "runtime/dds/reader.hpp"
#include "runtime/dds/writer.hpp"

using namespace std::chrono;
namespace dds = exg::dds;
namespace msg = exg::msg;

namespace {

struct Options {
  std::size_t size = 12;
  bool fixed = false;
  bool borrowed = false;
  double duration_s = 3, warmup_s = 0.5;
  double rate_hz = 10, window_s = 1;  // cloud-source
};

// ddsperf's ping/pong QoS: reliable, keep last 1. Throughput: reliable, keep all
// (flow control paces the writer), or keep last 16 for the fixed types, as Cyclone's
// shared-memory path takes only keep-last readers.
constexpr int kPingDepth = 1;
int data_depth(const Options& o) { return o.fixed ? 16 : 0; }

template <class T>
std::unique_ptr<T> make_message(std::size_t size) {
  auto m = std::make_unique<T>();
  if constexpr (std::is_same_v<T, msg::Blob>) m->data.assign(size > 12 ? size - 12 : 0, 0x5a);
  else m->data.fill(0x5a);
  return m;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// A command-QoS reader calling f(message) for every sample, or with `borrowed`
// f(its view) from where it was received.
template <class T, class F>
std::unique_ptr<dds::Reader<T>> reader(dds::Participant& pp, dds::Executor& ex, const char* topic, int depth,
                                       bool borrowed, F f) {
  if constexpr (msg::Viewable<T>)
    if (borrowed)
      return std::make_unique<dds::Reader<T>>(pp, ex, topic, dds::QosProfile::command,
                                              [f](dds::Borrowed<T>&& m) { f(*m); }, depth);
  return std::make_unique<dds::Reader<T>>(pp, ex, topic, dds::QosProfile::command, [f](const T& m) { f(m); }, depth);
}

template <class T>
int pong(const Options& o) {
  dds::Participant pp("exg/bench/pong");
  dds::Executor ex(pp);
  dds::Writer<T> out(pp, "exg/bench/pong", dds::QosProfile::command, kPingDepth);
  const auto in = reader<T>(pp, ex, "exg/bench/ping", kPingDepth, o.borrowed, [&](const auto& m) { out.write(m); });
  ex.start();
  std::this_thread::sleep_for(duration<double>(o.duration_s));
  return 0;
}

template <class T>
int ping(const Options& o) {
  dds::Participant pp("exg/bench/ping");
  dds::Writer<T> out(pp, "exg/bench/ping", dds::QosProfile::command, kPingDepth);
  dds::Reader<T> in(pp, "exg/bench/pong", dds::QosProfile::command, kPingDepth);
  const dds_entity_t ws = dds_create_waitset(pp.handle());
  dds_waitset_attach(ws, dds_create_readcondition(in.handle(), DDS_ANY_STATE), 0);
  if (!out.wait_for_readers(1, seconds(10))) {
    std::fprintf(stderr, "ping: no pong found\n");
    return 1;
  }
  while (in.matched() == 0) std::this_thread::sleep_for(milliseconds(5));
  auto m = make_message<T>(o.size);
  std::vector<double> rtt_us;
  const auto start = steady_clock::now();
  while (true) {
    const auto t0 = steady_clock::now();
    if (t0 - start > duration<double>(o.warmup_s + o.duration_s)) break;
    ++m->seq;
    out.write(*m);
    bool got = false;
    while (!got) {
      if (dds_waitset_wait(ws, nullptr, 0, DDS_SECS(2)) <= 0) {
        // A first ping can go before pong's reader has matched this writer (discovery
        // is seen from both ends at different times) and, volatile, is then not
        // resent: in the warm-up, ping again.
        if (steady_clock::now() - start < duration<double>(o.warmup_s) + seconds(2)) {
          out.write(*m);
          continue;
        }
        std::fprintf(stderr, "ping: pong lost (seq %llu)\n", static_cast<unsigned long long>(m->seq));
        return 1;
      }
      in.take_each([&](const T& r) { got = got || r.seq == m->seq; });
    }
    if (t0 - start > duration<double>(o.warmup_s))
      rtt_us.push_back(duration<double, std::micro>(steady_clock::now() - t0).count());
  }
  std::printf("size %zu median %.3fus count %zu\n", o.size, median(rtt_us), rtt_us.size());
  return 0;
}

template <class T>
int pub(const Options& o) {
  dds::Participant pp("exg/bench/pub");
  // As ddsperf: small samples batched into packets (flushed at the end); set once the
  // domain exists, before the writer, which takes it up when it is made.
  dds_write_set_batch(true);
  dds::Writer<T> out(pp, "exg/bench/data", dds::QosProfile::command, data_depth(o));
  if (!out.wait_for_readers(1, seconds(10))) {
    std::fprintf(stderr, "pub: no sub found\n");
    return 1;
  }
  auto m = make_message<T>(o.size);
  for (const auto end = steady_clock::now() + duration<double>(o.duration_s); steady_clock::now() < end;) {
    ++m->seq;
    out.write(*m);
  }
  dds_write_flush(out.handle());
  return 0;
}

// Counts what arrives; prints the mean rate from the first sample to the last, and
// that window's length (shorter than the publisher's run when delivery stalled). It
// stops half a second after the last sample, or after --duration.
template <class T>
int sub(const Options& o) {
  dds::Participant pp("exg/bench/sub");
  dds::Executor ex(pp);
  std::atomic<int64_t> first_ns{0}, last_ns{0}, count{0};
  const auto now_ns = [] { return duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count(); };
  const auto arrived = [&] {
    last_ns = now_ns();
    if (count++ == 0) first_ns = last_ns.load();
  };
  const auto in = reader<T>(pp, ex, "exg/bench/data", data_depth(o), o.borrowed, [&](const auto&) { arrived(); });
  ex.start();
  for (const auto end = steady_clock::now() + duration<double>(o.duration_s); steady_clock::now() < end;) {
    std::this_thread::sleep_for(milliseconds(50));
    if (count > 0 && now_ns() - last_ns > 500'000'000) break;
  }
  ex.stop();
  const double window = (last_ns - first_ns) / 1e9;
  const double rate = count > 1 && window > 0 ? (count - 1) / window : NAN;
  std::printf("size %zu samples %lld window %.3f s rate %.1f samples/s %.2f MB/s\n", o.size,
              static_cast<long long>(count.load()), window, rate, rate * o.size / 1e6);
  return count > 1 ? 0 : 1;
}

// The sim's first cloud on exg/sim/points, then written again on exg/bench/points at
// --rate for --duration (each with the next stamp): a steady stream of a real fused
// scene at a rate the sim's three software-rendered cameras cannot keep on two cores.
// Prints "window" as the last --window seconds begin and, at the end, how many it
// wrote in them (bench/cloud_cpu.sh measures perception over that window).
int cloud_source(const Options& o) {
  dds::Participant pp("exg/bench/clouds");
  dds::Executor ex(pp);
  std::mutex m;
  dds::Borrowed<msg::PointCloud> first;
  dds::Reader<msg::PointCloud> in(pp, ex, "exg/sim/points", dds::QosProfile::sensor,
                                  [&](dds::Borrowed<msg::PointCloud>&& c) {
                                    std::lock_guard lock(m);
                                    if (!first) first = std::move(c);
                                  });
  ex.start();
  msg::PointCloud cloud;
  for (const auto deadline = steady_clock::now() + seconds(30);; std::this_thread::sleep_for(milliseconds(20))) {
    std::lock_guard lock(m);
    if (first) {
      cloud = msg::Traits<msg::PointCloud>::message(*first);
      first.reset();  // before its reader goes: under shared memory its chunk is the reader's
      break;
    }
    if (steady_clock::now() > deadline) {
      std::fprintf(stderr, "cloud-source: no cloud on exg/sim/points in 30 s\n");
      return 1;
    }
  }
  ex.stop();
  dds::Writer<msg::PointCloud> out(pp, "exg/bench/points", dds::QosProfile::sensor);
  const auto period = duration_cast<steady_clock::duration>(duration<double>(1.0 / o.rate_hz));
  const auto start = steady_clock::now(), end = start + duration_cast<steady_clock::duration>(duration<double>(o.duration_s));
  const auto window_start = end - duration_cast<steady_clock::duration>(duration<double>(o.window_s));
  int64_t in_window = 0;
  std::printf("streaming\n");
  std::fflush(stdout);
  bool window_open = false;
  for (auto next = start; next < end; next += period) {
    std::this_thread::sleep_until(next);
    if (next >= window_start && !window_open) {
      window_open = true;
      std::printf("window\n");  // the measurer takes its first reading now
      std::fflush(stdout);
    }
    cloud.header.stamp.nanosec += 1;
    out.write(cloud);
    if (window_open) ++in_window;
  }
  std::printf("points %zu clouds-in-window %lld\n", cloud.points.size() / 3, static_cast<long long>(in_window));
  return 0;
}

// The median over --duration of one copy of --size bytes between two buffers that
// stay allocated (as a reused message's would): what a copy per hop costs.
int copy_bandwidth(const Options& o) {
  std::vector<unsigned char> from(o.size, 0x5a), to(o.size, 0);
  std::vector<double> gbs;
  for (const auto end = steady_clock::now() + duration<double>(o.duration_s); steady_clock::now() < end;) {
    const auto t0 = steady_clock::now();
    std::memcpy(to.data(), from.data(), o.size);
    const double s = duration<double>(steady_clock::now() - t0).count();
    from[gbs.size() % o.size] = to[(gbs.size() + 1) % o.size];  // keeps the copy from being optimised away
    gbs.push_back(o.size / s / 1e9);
  }
  std::printf("size %zu memcpy %.2f GB/s\n", o.size, median(gbs));
  return 0;
}

template <template <class> class Run>
int with_type(const Options& o) {
  if (!o.fixed) return Run<msg::Blob>{}(o);
  switch (o.size) {
    case 12: return Run<msg::Fixed12>{}(o);
    case 65536: return Run<msg::Fixed64k>{}(o);
    case 409600: return Run<msg::Fixed400k>{}(o);
    case 4194304: return Run<msg::Fixed4m>{}(o);
  }
  std::fprintf(stderr, "--fixed: no fixed-size type of %zu bytes (12, 65536, 409600, 4194304)\n", o.size);
  return 2;
}

template <class T> struct Pong { int operator()(const Options& o) { return pong<T>(o); } };
template <class T> struct Ping { int operator()(const Options& o) { return ping<T>(o); } };
template <class T> struct Pub { int operator()(const Options& o) { return pub<T>(o); } };
template <class T> struct Sub { int operator()(const Options& o) { return sub<T>(o); } };

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"exg_bench_dds: latency and throughput through runtime/dds between two processes (as ddsperf)"};
  app.require_subcommand(1);
  Options o;
  const auto common = [&](CLI::App* c) {
    c->add_option("--duration", o.duration_s, "seconds to run")->capture_default_str();
    c->add_flag("--fixed", o.fixed, "use the fixed-size type of --size (shared-memory capable)");
    c->add_flag("--borrowed", o.borrowed, "pong and sub take samples in place (dds::Borrowed); not with --fixed")
        ->excludes("--fixed");
    c->add_option("--size", o.size, "payload bytes, as ddsperf counts them (>= 12)")
        ->capture_default_str()->check(CLI::Range(12, 1 << 26));
    return c;
  };
  auto* po = common(app.add_subcommand("pong", "echo pings"));
  auto* pi = common(app.add_subcommand("ping", "send pings and report the median round trip"));
  pi->add_option("--warmup", o.warmup_s, "seconds before measuring")->capture_default_str();
  auto* pb = common(app.add_subcommand("pub", "publish as fast as flow control allows"));
  auto* sb = common(app.add_subcommand("sub", "receive and report the mean rate"));
  auto* mc = common(app.add_subcommand("memcpy", "this machine's copy bandwidth at --size (median GB/s)"));
  auto* cs = common(app.add_subcommand("cloud-source", "the sim's first cloud, written again on exg/bench/points at --rate"));
  cs->add_option("--rate", o.rate_hz, "clouds per second")->capture_default_str()->check(CLI::Range(0.1, 1000.0));
  cs->add_option("--window", o.window_s, "count the clouds written in the last this many seconds")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    if (po->parsed()) return with_type<Pong>(o);
    if (pi->parsed()) return with_type<Ping>(o);
    if (pb->parsed()) return with_type<Pub>(o);
    if (sb->parsed()) return with_type<Sub>(o);
    if (mc->parsed()) return copy_bandwidth(o);
    if (cs->parsed()) return cloud_source(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "exg_bench_dds: %s\n", e.what());
    return 1;
  }
  return 2;
}
