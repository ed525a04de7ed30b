// Deterministic random streams: one seeded generator per consumer, portable across
// standard libraries (SPEC §3).
//
// std::mt19937_64's output sequence is fixed by the C++ standard; the distributions in
// <random> are not, so uniform and Gaussian draws are made here from the raw 64-bit
// integers. Each consumer (sensor noise, controller choices, …) gets its own stream,
// derived from the run's seed and the consumer's name, so adding a consumer leaves the
// others' draws unchanged.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string_view>

#include "core/angle.h"

namespace irslam {

// SplitMix64 finaliser: a bijective 64-bit mixer (Steele, Lea, Flood 2014).
inline constexpr std::uint64_t Mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// FNV-1a 64-bit hash of a consumer name.
inline constexpr std::uint64_t HashName(std::string_view name) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ull;
  }
  return h;
}

class RandomStream {
 public:
  // The stream of consumer `name` in a run seeded with `run_seed`.
  RandomStream(std::uint64_t run_seed, std::string_view name)
      : engine_(Mix64(Mix64(run_seed) ^ HashName(name))) {}

  std::uint64_t NextU64() { return engine_(); }

  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

  // Standard normal by the Box–Muller transform (both values used).
  double Gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = Uniform();
    while (u1 <= 0.0) u1 = Uniform();
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
  }
  double Gaussian(double mean, double sigma) { return mean + sigma * Gaussian(); }

 private:
  std::mt19937_64 engine_;
  double spare_{0.0};
  bool has_spare_{false};
};

}  // namespace irslam
