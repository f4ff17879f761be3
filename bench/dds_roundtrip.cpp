// Round-trip latency through runtime/dds between two processes, the way ddsperf's
// ping/pong measures it: `exg_bench_dds pong` echoes every Blob it receives (on a
// component-style Executor), `exg_bench_dds ping --size N` sends one Blob, waits
// for its echo, and repeats, then prints the median round trip.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <csignal>
#include <thread>

#include <CLI/CLI.hpp>

#include "runtime/dds/reader.hpp"
#include "runtime/dds/writer.hpp"

using namespace std::chrono;
using exg::msg::Blob;
namespace dds = exg::dds;

namespace {

// ddsperf's ping/pong QoS: reliable, keep last 1 (the state profile without durability).
constexpr auto kQos = dds::QosProfile::command;
constexpr int kDepth = 1;

// The same without runtime/dds: a waitset, dds_take and dds_write of the C sample.
int pong_raw(double duration_s) {
  dds::Participant pp("exg/bench/pong");
  dds::Writer<Blob> out(pp, "exg/bench/pong", kQos, kDepth);
  dds::Reader<Blob> in(pp, "exg/bench/ping", kQos, kDepth);
  const dds_entity_t ws = dds_create_waitset(pp.handle());
  dds_waitset_attach(ws, dds_create_readcondition(in.handle(), DDS_ANY_STATE), 0);
  const auto end = steady_clock::now() + duration<double>(duration_s);
  while (steady_clock::now() < end) {
    dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(100));
    void* samples[1] = {nullptr};
    dds_sample_info_t info;
    if (dds_take(in.handle(), samples, &info, 1, 1) == 1) {
      if (info.valid_data) dds_write(out.handle(), samples[0]);
      dds_return_loan(in.handle(), samples, 1);
    }
  }
  return 0;
}

int pong(double duration_s) {
  dds::Participant pp("exg/bench/pong");
  dds::Executor ex(pp);
  dds::Writer<Blob> out(pp, "exg/bench/pong", kQos, kDepth);
  dds::Reader<Blob> in(pp, ex, "exg/bench/ping", kQos, [&](const Blob& b) { out.write(b); }, kDepth);
  ex.start();
  std::this_thread::sleep_for(duration<double>(duration_s));
  return 0;
}

int ping(std::size_t size, double duration_s, double warmup_s) {
  dds::Participant pp("exg/bench/ping");
  dds::Writer<Blob> out(pp, "exg/bench/ping", kQos, kDepth);
  dds::Reader<Blob> in(pp, "exg/bench/pong", kQos, kDepth);
  const dds_entity_t ws = dds_create_waitset(pp.handle());
  dds_waitset_attach(ws, dds_create_readcondition(in.handle(), DDS_ANY_STATE), 0);
  if (!out.wait_for_readers(1, seconds(10))) {
    std::fprintf(stderr, "ping: no pong found\n");
    return 1;
  }
  while (in.matched() == 0) std::this_thread::sleep_for(milliseconds(5));
  Blob b;
  b.data.assign(size, 0x5a);
  std::vector<double> rtt_us;
  const auto start = steady_clock::now();
  while (true) {
    const auto t0 = steady_clock::now();
    if (t0 - start > duration<double>(warmup_s + duration_s)) break;
    ++b.seq;
    out.write(b);
    bool got = false;
    while (!got) {
      if (dds_waitset_wait(ws, nullptr, 0, DDS_SECS(2)) <= 0) {
        std::fprintf(stderr, "ping: pong lost (seq %llu)\n", static_cast<unsigned long long>(b.seq));
        return 1;
      }
      for (const Blob& r : in.take()) got = got || r.seq == b.seq;
    }
    if (t0 - start > duration<double>(warmup_s))
      rtt_us.push_back(duration<double, std::micro>(steady_clock::now() - t0).count());
  }
  std::sort(rtt_us.begin(), rtt_us.end());
  const auto pct = [&](double p) { return rtt_us[static_cast<std::size_t>(p * (rtt_us.size() - 1))]; };
  std::printf("size %zu median %.3fus p90 %.3fus min %.3fus cnt %zu\n", size, pct(0.5), pct(0.9), rtt_us.front(),
              rtt_us.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"exg_bench_dds: round-trip latency through runtime/dds (ping/pong, as ddsperf)"};
  app.require_subcommand(1);
  double duration_s = 3, warmup_s = 0.5;
  std::size_t size = 12;
  bool raw = false;
  auto* po = app.add_subcommand("pong", "echo pings");
  po->add_flag("--raw", raw, "bypass runtime/dds (C samples on a plain waitset), for comparison");
  po->add_option("--duration", duration_s, "seconds to run")->capture_default_str();
  auto* pi = app.add_subcommand("ping", "send pings and report the round trip");
  pi->add_option("--size", size, "payload bytes")->capture_default_str();
  pi->add_option("--duration", duration_s, "seconds to measure")->capture_default_str();
  pi->add_option("--warmup", warmup_s, "seconds before measuring")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (po->parsed()) return raw ? pong_raw(duration_s) : pong(duration_s);
  return ping(size, duration_s, warmup_s);
}
