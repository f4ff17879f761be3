// Runs the Google Benchmarks registered in this binary with exgrasp's defaults —
// repeated, medians reported, repetitions of different benchmarks interleaved at
// random so a baseline and what it is compared with see the same background load —
// and hands back each benchmark's median for the binary to turn into table rows.
// Google Benchmark's own flags still work and override the defaults; `--json PATH`
// (ours) appends the rows there.
#pragma once
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

namespace exg::bench {

struct Median {
  double real_ms = 0;                       // median wall time of one iteration
  std::map<std::string, double> counters;  // median of each user counter
};

class MedianCollector : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.aggregate_name != "median") continue;
      // Keyed by name and arguments ("perceive/20000"), without the run options.
      const auto& n = r.run_name;
      Median& m = medians[n.args.empty() ? n.function_name : n.function_name + "/" + n.args];
      m.real_ms = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit) * 1e3;
      for (const auto& [name, c] : r.counters) m.counters[name] = c.value;
    }
  }
  std::map<std::string, Median> medians;
};

// Median of a benchmark that ran; throws if it did not (filtered out, or failed).
inline const Median& median_of(const std::map<std::string, Median>& medians, const std::string& name) {
  const auto it = medians.find(name);
  if (it == medians.end()) throw std::runtime_error("benchmark " + name + " did not run");
  return it->second;
}

// Parses argv (Google Benchmark's flags and --json), runs everything, returns the
// medians by benchmark name; `json_path` gets the --json value ("" when not given).
inline std::map<std::string, Median> run_benchmarks(int argc, char** argv, int repetitions, std::string& json_path) {
  std::vector<std::string> args{argv[0], "--benchmark_repetitions=" + std::to_string(repetitions),
                                "--benchmark_report_aggregates_only=true",
                                "--benchmark_enable_random_interleaving=true"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else if (a.rfind("--json=", 0) == 0) json_path = a.substr(7);
    else args.push_back(a);
  }
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  int n = static_cast<int>(cargs.size());
  benchmark::Initialize(&n, cargs.data());
  if (benchmark::ReportUnrecognizedArguments(n, cargs.data())) std::exit(2);
  MedianCollector reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return reporter.medians;
}

}  // namespace exg::bench
