// A small, platform-independent random source: splitmix64. The standard
// library's distributions may differ between implementations; seeded
// simulations and plans must not.
#pragma once

#include <cmath>
#include <cstdint>

namespace conav::core {

/// splitmix64's finaliser: scrambles a seed (or combines seeds).
inline std::uint64_t mixSeed(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(mixSeed(seed)) {}
  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    return mixSeed(state_);
  }
  /// Uniform in [0, 1) from 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box–Muller on two uniforms; one value per call).
  double gaussian() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace conav::core
