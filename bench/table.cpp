// Prints `make bench`'s one table from the rows every benchmark appended under
// out/bench/ (JSON lines, bench/rows.hpp), in the order given, and writes them all,
// ratios and verdicts included, to one JSON file.
//   exg_bench_table --out out/bench/bench.json out/bench/dds.jsonl out/bench/sim.jsonl ...
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

using json = nlohmann::json;

namespace {

std::string fmt(double v) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  const double a = std::fabs(v);
  std::snprintf(b, sizeof b, a >= 1000 ? "%.0f" : a >= 100 ? "%.1f" : a >= 1 ? "%.2f" : "%.3f", v);
  return b;
}

// A number of the row; NaN where it is missing or null (a figure that failed).
double num(const json& r, const char* key) {
  const auto it = r.find(key);
  return it != r.end() && it->is_number() ? it->get<double>() : NAN;
}

// The row's target as text and whether it is met ("" when it has none).
std::pair<std::string, std::string> verdict(const json& r, double ratio) {
  std::string target;
  bool met = true;
  const auto bound = [&](const char* key, const char* text, double x, bool upper) {
    if (!r.contains(key)) return;
    const double b = r[key].get<double>();
    target += (target.empty() ? "" : ", ") + std::string(text) + fmt(b);
    met = met && std::isfinite(x) && (upper ? x <= b : x >= b);
  };
  const double v = num(r, "value");
  bound("max", "<= ", v, true);
  bound("min", ">= ", v, false);
  bound("ratio_max", "ratio <= ", ratio, true);
  bound("ratio_min", "ratio >= ", ratio, false);
  if (target.empty()) return {"", ""};
  return {target, met ? "met" : "MISSED"};
}

}  // namespace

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
      const double base = num(r, "baseline_value"), v = num(r, "value");
      const double ratio = std::isfinite(base) && base != 0 ? v / base : NAN;
      if (std::isfinite(ratio)) r["ratio"] = ratio;
      const auto [target, met] = verdict(r, ratio);
      if (!target.empty()) r["target"] = target, r["met"] = met == "met";
      all.push_back(r);
    }
  }

  std::printf("%-11s %-50s %11s %-8s %11s %-22s %7s  %s\n", "group", "figure", "value", "unit", "baseline", "(of)",
              "ratio", "target");
  std::string last_group;
  for (const auto& r : all) {
    const std::string group = r.value("group", "");
    if (group != last_group && !last_group.empty()) std::printf("\n");
    last_group = group;
    std::string target = r.value("target", "");
    if (!target.empty()) target += r["met"].get<bool>() ? "  met" : "  MISSED";
    std::string note = r.value("note", "");
    if (!note.empty()) target += (target.empty() ? "" : "; ") + note;
    std::printf("%-11s %-50s %11s %-8s %11s %-22s %7s  %s\n", group.c_str(), r.value("figure", "").c_str(),
                fmt(num(r, "value")).c_str(), r.value("unit", "").c_str(),
                fmt(num(r, "baseline_value")).c_str(), r.value("baseline", "").c_str(),
                fmt(num(r, "ratio")).c_str(), target.c_str());
  }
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
