#pragma once
// Deterministic random streams. One seed per run; every consumer derives its own stream by
// name (deriveSeed), so adding a consumer never shifts another's numbers. No global RNG.
// Generator: xoshiro256** (Blackman & Vigna, 2018), seeded through splitmix64. Distributions
// are implemented here, not taken from <random>, so that outputs do not depend on the standard
// library's implementation.
#include <cstdint>
#include <string_view>

namespace marblebot {

/// A stream seed derived from the run seed and a consumer name (e.g. "lidar", "marbles").
std::uint64_t deriveSeed(std::uint64_t run_seed, std::string_view stream_name);

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed);
  RandomStream(std::uint64_t run_seed, std::string_view stream_name)
      : RandomStream(deriveSeed(run_seed, stream_name)) {}

  std::uint64_t nextU64();
  /// Uniform in [0, 1).
  double uniform01();
  /// Uniform in [low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform01(); }
  /// Uniform integer in [0, n), n > 0 (unbiased, by rejection).
  std::uint64_t uniformIndex(std::uint64_t n);
  /// Normal distribution (Marsaglia polar method).
  double gaussian(double mean, double stddev);

 private:
  std::uint64_t state_[4];
  bool has_spare_gaussian_ = false;
  double spare_gaussian_ = 0.0;
};

}  // namespace marblebot
