#pragma once
// Seeded random numbers for the simulator. Every random stream is derived from a base seed
// and a stream name, so adding a new stream never shifts the numbers of another, and the
// same (scenario, seed) gives the same numbers on every platform: the Gaussian sampler is
// our own (Box-Muller on 53-bit uniforms) because std::normal_distribution is
// implementation-defined.
#include <cmath>
#include <cstdint>
#include <random>
#include <string_view>

namespace canyon::sim {

/// SplitMix64 step: a good 64-bit mixer for deriving seeds.
inline uint64_t splitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Seed of the stream `name` (and optional index) under `base`.
inline uint64_t deriveSeed(uint64_t base, std::string_view name, uint64_t index = 0) {
  uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a over the name
  for (char c : name) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001B3ull;
  return splitMix64(splitMix64(base ^ h) + index);
}

class Rng {
 public:
  explicit Rng(uint64_t seed) : eng_(seed) {}

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(eng_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi].
  int uniformInt(int lo, int hi) {
    const auto span = static_cast<uint64_t>(static_cast<int64_t>(hi) - lo + 1);
    return lo + static_cast<int>(eng_() % span);
  }
  bool bernoulli(double p) { return uniform() < p; }

  /// Standard normal (Box-Muller, the second value cached).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * 3.14159265358979323846 * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * 3.14159265358979323846 * u2);
  }
  double normal(double sigma) { return sigma * normal(); }

  uint64_t next() { return eng_(); }

 private:
  std::mt19937_64 eng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace canyon::sim
