// The rows of `make bench`'s table (bench/rows.hpp writes them): the ratio to the
// baseline, the target as text and whether it is met, and the printed table.
#pragma once
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

namespace exg::bench {

using json = nlohmann::json;

inline std::string fmt(double v) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  const double a = std::fabs(v);
  std::snprintf(b, sizeof b, a >= 1000 ? "%.0f" : a >= 100 ? "%.1f" : a >= 1 ? "%.2f" : "%.3f", v);
  return b;
}

// A number of the row; NaN where it is missing or null (a figure that failed).
inline double num(const json& r, const char* key) {
  const auto it = r.find(key);
  return it != r.end() && it->is_number() ? it->get<double>() : NAN;
}

// The row's target as text ("" when it has none) and whether it is met.
inline std::pair<std::string, bool> verdict(const json& r, double ratio) {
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
  return {target, met};
}

// The row with "ratio" (value / baseline_value, where both are numbers), "target" and
// "met" (where it has a bound) added.
inline json annotate(json r) {
  const double base = num(r, "baseline_value"), v = num(r, "value");
  const double ratio = std::isfinite(base) && base != 0 ? v / base : NAN;
  if (std::isfinite(ratio)) r["ratio"] = ratio;
  const auto [target, met] = verdict(r, ratio);
  if (!target.empty()) r["target"] = target, r["met"] = met;
  return r;
}

// The table, one line per row, a blank line between groups.
inline std::string format_table(const json& rows) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-11s %-50s %11s %-8s %11s %-22s %7s  %s\n", "group", "figure", "value", "unit",
                "baseline", "(of)", "ratio", "target");
  out += line;
  std::string last_group;
  for (const auto& r : rows) {
    const std::string group = r.value("group", "");
    if (group != last_group && !last_group.empty()) out += "\n";
    last_group = group;
    std::string target = r.value("target", "");
    if (!target.empty()) target += r["met"].get<bool>() ? "  met" : "  MISSED";
    const std::string note = r.value("note", "");
    if (!note.empty()) target += (target.empty() ? "" : "; ") + note;
    std::snprintf(line, sizeof line, "%-11s %-50s %11s %-8s %11s %-22s %7s  %s\n", group.c_str(),
                  r.value("figure", "").c_str(), fmt(num(r, "value")).c_str(), r.value("unit", "").c_str(),
                  fmt(num(r, "baseline_value")).c_str(), r.value("baseline", "").c_str(), fmt(num(r, "ratio")).c_str(),
                  target.c_str());
    out += line;
  }
  return out;
}

}  // namespace exg::bench
