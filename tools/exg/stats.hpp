// Small statistics the eval summary and the report share.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

namespace exg::cli {

// 95% Wilson score interval for k successes in n trials.
inline std::pair<double, double> wilson_interval(int k, int n) {
  if (n == 0) return {0, 0};
  const double z = 1.96, p = static_cast<double>(k) / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / (1 + z * z / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

// The label of the bin of width `step` from `lo` that holds x, e.g. "[0.15, 0.20)".
inline std::string bin_label(double x, double lo, double step) {
  const double a = lo + step * std::floor((x - lo) / step);
  char buf[48];
  std::snprintf(buf, sizeof buf, "[%.2f, %.2f)", a, a + step);
  return buf;
}

}  // namespace exg::cli
