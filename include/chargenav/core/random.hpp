#pragma once
/// Seeded randomness. Everything random in chargenav takes a seed and uses this
/// generator, so the same seed gives the same result on every platform:
/// std::mt19937_64's sequence is fixed by the standard, but the standard
/// distributions are not, so we draw through our own helpers.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace chargenav {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi] (inclusive), unbiased by rejection.
  std::int64_t uniform_int(std::int64_t lo, std::int64_t hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1u;
    if (span == 0) return static_cast<std::int64_t>(engine_());
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    std::uint64_t r;
    do { r = engine_(); } while (r >= limit);
    return lo + static_cast<std::int64_t>(r % span);
  }
  bool bernoulli(double p) { return uniform() < p; }
  /// Gaussian with the given mean and standard deviation, by Box-Muller from two
  /// uniform() draws (always exactly two, so the sequence after it does not depend
  /// on the value; the second variate of the pair is not kept). NB: the same seed
  /// gives the same sequence of uniforms everywhere; the value goes through
  /// std::log / std::sqrt / std::cos, so it may differ in the last bits between C
  /// libraries. sigma = 0 gives `mean` exactly.
  double normal(double mean, double sigma) {
    const double u1 = 1.0 - uniform();  // (0, 1]: the log is finite
    const double u2 = uniform();
    return mean + sigma * (std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2));
  }
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace chargenav
