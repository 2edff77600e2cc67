#pragma once
/// @file
/// Seeded random numbers. Every random choice in the library draws from an Rng whose seed the user
/// sets. The distributions are written here (not std::uniform_*_distribution) so that a seed gives
/// the same sequence with every standard library.

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace rearrange {

/// @brief The seeded random number generator every sampler takes: the same seed gives the same
/// draws.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : engine_(seed) {}

  /// Re-seeds the generator.
  void seed(std::uint64_t seed) { engine_.seed(seed); }

  /// A raw 64-bit draw.
  std::uint64_t next() { return engine_(); }

  /// Uniform in [0, 1).
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

  /// Uniform integer in [0, n); n must be > 0.
  std::uint64_t index(std::uint64_t n) {
    // Rejection sampling removes modulo bias.
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t x;
    do {
      x = engine_();
    } while (x >= limit);
    return x % n;
  }

  /// Uniform integer in [lo, hi] (inclusive).
  std::int64_t integer(std::int64_t lo, std::int64_t hi) {
    return lo + static_cast<std::int64_t>(index(static_cast<std::uint64_t>(hi - lo) + 1));
  }

  /// True with probability p.
  bool bernoulli(double p) { return uniform01() < p; }

  /// Standard normal draw (Box-Muller).
  double normal() {
    const double u1 = 1.0 - uniform01();
    const double u2 = uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

  /// Fisher-Yates shuffle.
  template <typename T>
  void shuffle(std::vector<T>& values) {
    for (std::size_t i = values.size(); i > 1; --i) std::swap(values[i - 1], values[index(i)]);
  }

  /// A seed for a child generator, so that independent streams derive from one user seed.
  std::uint64_t fork() { return engine_() ^ 0x9E3779B97F4A7C15ull; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace rearrange
