// A seeded random stream whose every draw is defined here, not by the standard library's
// distributions (whose results differ between implementations): std::mt19937_64's raw output
// is fixed by the standard, and the draws below are plain arithmetic on it. So one seed gives
// the same plan on every platform and compiler.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace marblebot::mapgen {

// SplitMix64 finaliser: derives independent stream seeds from (seed, stream id).
inline std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream) : engine_(mixSeed(seed, stream)) {}

  // Uniform in [0, 1), 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

  // Uniform integer in [lo, hi] (hi >= lo). Rejection sampling: exactly uniform.
  int uniformInt(int lo, int hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    std::uint64_t draw = engine_();
    while (draw >= limit) draw = engine_();
    return lo + static_cast<int>(draw % span);
  }

  bool chance(double probability) { return uniform01() < probability; }

  // A length in [lo_m, hi_m] on a grid of step_m (lo_m and hi_m are multiples of step_m).
  double steps(double lo_m, double hi_m, double step_m) {
    const int n = static_cast<int>(std::lround((hi_m - lo_m) / step_m));
    return lo_m + step_m * uniformInt(0, n);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace marblebot::mapgen
