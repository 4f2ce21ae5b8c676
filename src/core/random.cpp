#include "marblebot/core/random.h"

#include <cmath>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

// splitmix64 (Steele, Lea & Flood, 2014): a good mixer to expand one 64-bit seed.
std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t rotateLeft(std::uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

// FNV-1a over the stream name: a stable hash independent of the standard library.
std::uint64_t hashName(std::string_view name) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ull;
  }
  return h;
}

}  // namespace

std::uint64_t deriveSeed(std::uint64_t run_seed, std::string_view stream_name) {
  std::uint64_t mix = run_seed ^ rotateLeft(hashName(stream_name), 17);
  splitmix64(mix);
  return splitmix64(mix);
}

RandomStream::RandomStream(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& word : state_) word = splitmix64(x);
}

std::uint64_t RandomStream::nextU64() {
  // xoshiro256** 1.0
  const std::uint64_t result = rotateLeft(state_[1] * 5, 7) * 9;
  const std::uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = rotateLeft(state_[3], 45);
  return result;
}

double RandomStream::uniform01() {
  // The top 53 bits as a double in [0, 1).
  return static_cast<double>(nextU64() >> 11) * 0x1.0p-53;
}

std::uint64_t RandomStream::uniformIndex(std::uint64_t n) {
  MB_ASSERT(n > 0, "uniformIndex needs n > 0");
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t r;
  do {
    r = nextU64();
  } while (r >= limit);
  return r % n;
}

double RandomStream::gaussian(double mean, double stddev) {
  if (has_spare_gaussian_) {
    has_spare_gaussian_ = false;
    return mean + stddev * spare_gaussian_;
  }
  double u, v, s;
  do {
    u = 2.0 * uniform01() - 1.0;
    v = 2.0 * uniform01() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_gaussian_ = v * factor;
  has_spare_gaussian_ = true;
  return mean + stddev * u * factor;
}

}  // namespace marblebot
