// Seeds for decisions. An episode is a function of its seed and the code: every random
// draw a decision makes comes from a generator seeded by the episode and the step, so
// the same seed gives the same episode on any load and with any number of jobs.
#pragma once
#include <cstdint>

namespace exg::reposing {

// SplitMix64's finaliser over a and b: neighbouring inputs give unrelated seeds, and
// a decision's seed does not give away the episode's (whose box it would name).
constexpr uint64_t mix_seed(uint64_t a, uint64_t b) {
  uint64_t z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace exg::reposing
