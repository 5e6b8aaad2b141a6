#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace pmpc::sim {

/// Seeded random numbers that are identical on every platform and standard library.
///
/// std::uniform_real_distribution and std::normal_distribution are implementation-defined, so the
/// terrain generators and sensor noise draw from mt19937_64 (fully specified) and convert the bits
/// themselves: same seed, same terrain, on any machine.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform(); }
  /// Uniform in [-amplitude, amplitude).
  double symmetric(double amplitude) { return uniform(-amplitude, amplitude); }
  /// Standard normal by Box-Muller (both values of a pair are used).
  double gaussian() {
    if (hasSpare_) {
      hasSpare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log stays finite
    const double u2 = uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    constexpr double kTwoPi = 6.283185307179586;
    spare_ = radius * std::sin(kTwoPi * u2);
    hasSpare_ = true;
    return radius * std::cos(kTwoPi * u2);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool hasSpare_ = false;
};

}  // namespace pmpc::sim
