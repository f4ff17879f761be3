// libFuzzer target: perception of a point cloud. The input is little-endian int16
// triples mapped onto a volume a little larger than the bin (so that clustering and
// box fitting are reached, not only the crop), with the extreme values standing
// for NaN and Inf. Any cloud either gives an object with finite numbers or a
// PerceptionError; anything else is a bug.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include "components/perception/perception.hpp"

namespace {

float coordinate(int16_t v, double lo, double hi) {
  if (v == std::numeric_limits<int16_t>::min()) return std::numeric_limits<float>::quiet_NaN();
  if (v == std::numeric_limits<int16_t>::max()) return std::numeric_limits<float>::infinity();
  return static_cast<float>(lo + (hi - lo) * (v + 32768.0) / 65535.0);
}

bool finite(const std::vector<float>& v) {
  for (float x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const exg::perception::PerceptionParams params;
  const auto& bin = params.bin;
  const double lo[3] = {bin.center_x - bin.half_x - 0.05, bin.center_y - bin.half_y - 0.05, 0.0};
  const double hi[3] = {bin.center_x + bin.half_x + 0.05, bin.center_y + bin.half_y + 0.05, 0.3};
  std::vector<float> xyz;
  for (std::size_t i = 0; i + 6 <= size; i += 6)
    for (int k = 0; k < 3; ++k) {
      int16_t v;
      std::memcpy(&v, data + i + 2 * k, 2);
      xyz.push_back(coordinate(v, lo[k], hi[k]));
    }
  try {
    const auto o = exg::perception::estimate_object(xyz, params);
    if (!o.box_pose.matrix().allFinite() || !o.box_size.allFinite() || !finite(o.completed) || !finite(o.visible) ||
        !finite(o.completed_normals)) {
      std::fprintf(stderr, "perception gave non-finite numbers for %zu points\n", xyz.size() / 3);
      std::abort();
    }
  } catch (const exg::perception::PerceptionError&) {
  }
  return 0;
}
