#pragma once
// A seeded random stream whose values do not depend on the standard library's distributions,
// so a seed gives the same packing with any compiler.
#include <cstdint>
#include <random>

namespace densus {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace densus
