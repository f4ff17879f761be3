// The one format every benchmark's figures take on their way into `make bench`'s
// table: JSON lines, one figure each, appended to a file under out/bench/ that
// bench/table.cpp prints and merges. A figure with a baseline run in the same
// command carries the baseline's value; the table computes the ratio. A target is a
// bound on the value or on the ratio.
#pragma once
#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace exg::bench {

struct Row {
  std::string figure;
  double value = NAN;
  std::string unit;
  std::string baseline;               // what the value is compared with ("ddsperf", "bare mj_step")
  double baseline_value = NAN;
  std::optional<double> max, min;                // target on the value
  std::optional<double> ratio_max, ratio_min;    // target on value / baseline_value
  std::string note;
};

inline nlohmann::json to_json(const std::string& group, const Row& r) {
  nlohmann::json j{{"group", group}, {"figure", r.figure}, {"value", r.value}, {"unit", r.unit}};
  if (!r.baseline.empty()) j["baseline"] = r.baseline, j["baseline_value"] = r.baseline_value;
  if (r.max) j["max"] = *r.max;
  if (r.min) j["min"] = *r.min;
  if (r.ratio_max) j["ratio_max"] = *r.ratio_max;
  if (r.ratio_min) j["ratio_min"] = *r.ratio_min;
  if (!r.note.empty()) j["note"] = r.note;
  return j;
}

// Appends the rows to `path` (JSON lines). An empty path writes nothing.
inline void append_rows(const std::string& path, const std::string& group, const std::vector<Row>& rows) {
  if (path.empty()) return;
  std::ofstream out(path, std::ios::app);
  if (!out) throw std::runtime_error("cannot write " + path);
  for (const Row& r : rows) out << to_json(group, r).dump() << "\n";
}

}  // namespace exg::bench
