// Prints `make bench`'s one table from the rows every benchmark appended under
// out/bench/ (JSON lines, bench/rows.hpp), in the order given, and writes them all,
// ratios and verdicts included, to one JSON file.
//   exg_bench_table --out out/bench/bench.json out/bench/dds.jsonl out/bench/sim.jsonl ...
#include <cstdio>
#include <fstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/table.hpp"

using exg::bench::json;

int main(int argc, char** argv) {
  CLI::App app{"exg_bench_table: print the benchmark rows as one table and merge them into one JSON file"};
  std::vector<std::string> files;
  std::string out;
  app.add_option("files", files, "JSON-lines files of rows, in table order")->required();
  app.add_option("--out", out, "merged JSON file to write");
  CLI11_PARSE(app, argc, argv);

  json all = json::array();
  for (const auto& f : files) {
    std::ifstream in(f);
    if (!in) {
      std::fprintf(stderr, "exg_bench_table: %s is missing (its benchmark failed?)\n", f.c_str());
      continue;
    }
    int line_no = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_no;
      if (line.empty()) continue;
      json r = json::parse(line, nullptr, false);
      if (r.is_discarded()) {
        std::fprintf(stderr, "exg_bench_table: %s:%d is not JSON\n", f.c_str(), line_no);
        continue;
      }
      all.push_back(exg::bench::annotate(r));
    }
  }

  std::fputs(exg::bench::format_table(all).c_str(), stdout);
  if (!out.empty()) {
    std::ofstream o(out);
    o << all.dump(1) << "\n";
    if (!o) {
      std::fprintf(stderr, "exg_bench_table: cannot write %s\n", out.c_str());
      return 1;
    }
  }
  return 0;
}
