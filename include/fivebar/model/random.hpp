// A small deterministic generator (splitmix64) with uniform and truncated-normal draws: the same
// numbers on every platform and compiler, so seeded studies are reproducible.
#pragma once

#include <cmath>
#include <cstdint>

namespace fivebar {

struct Rng {
  std::uint64_t state;
  // One independent stream per (seed, index): Monte Carlo trial i, generated problem i, ...
  // The start state is a hash of both, so streams do not overlap (splitmix64 with states s and
  // s + k·G would repeat each other's draws shifted by k).
  static Rng stream(std::uint64_t seed, std::uint64_t index) {
    return Rng{mix(mix(seed ^ 0x5851F42D4C957F2Dull) ^ mix(index + 0x2545F4914F6CDD1Dull))};
  }
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint64_t next() {
    return mix(state += 0x9E3779B97F4A7C15ull);
  }
  double uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }  // (0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal truncated at |z| ≤ 3 (Box-Muller with rejection).
  double normal3() {
    for (;;) {
      const double z = std::sqrt(-2.0 * std::log(uniform())) * std::cos(6.283185307179586 * uniform());
      if (std::abs(z) <= 3.0) return z;
    }
  }
};

}  // namespace fivebar
