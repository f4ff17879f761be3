// How the executive tells, as a robot would, that it holds what it grasped: from the
// gripper's own width, never from the simulator's contacts. The fingers closed on
// something (not all the way, on nothing) and kept that width through the lift and
// the hold (an object that slips out lets them close; one that turns in the grasp
// changes the width). The evaluator judges success on its own, from the ground truth.
#pragma once
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace exg::executive {

struct GraspJudgement {
  double min_width_m = 0.01;  // narrower than this: the fingers closed on nothing
  double max_drift_m = 0.005;  // the width may change this much from the close to the end of the hold
};

// The narrowest and widest the fingers were during one command.
struct WidthSpan {
  double min_m = 0;
  double max_m = 0;
};

// Empty when the widths measured from the close to the end of the hold (the close's
// final width first, then each later command's span) say an object is held; else why
// not, with the numbers.
inline std::string judge_grasp(const std::vector<WidthSpan>& after_close, const GraspJudgement& j = {}) {
  if (after_close.empty()) return "no finger width was measured after the close";
  double lo = after_close.front().min_m, hi = after_close.front().max_m;
  for (const WidthSpan& s : after_close) lo = std::min(lo, s.min_m), hi = std::max(hi, s.max_m);
  char why[160];
  if (after_close.front().min_m < j.min_width_m) {
    std::snprintf(why, sizeof why, "the fingers closed on nothing (%.1f mm apart)", 1000 * after_close.front().min_m);
    return why;
  }
  if (lo < j.min_width_m) {
    std::snprintf(why, sizeof why, "the fingers closed to %.1f mm during lift and hold: the object slipped out",
                  1000 * lo);
    return why;
  }
  if (hi - lo > j.max_drift_m) {
    std::snprintf(why, sizeof why, "the finger width changed by %.1f mm during lift and hold: the object moved in the grasp",
                  1000 * (hi - lo));
    return why;
  }
  return "";
}

}  // namespace exg::executive
