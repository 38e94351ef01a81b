// exp_nonpositive and log_positive (engine/reproducible_math.hpp) against the C library, in ulp.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "engine/reproducible_math.hpp"

using densus::exp_nonpositive;
using densus::log_positive;

namespace {

/// Distance in representable doubles between two finite doubles of the same sign.
std::int64_t ulps(double a, double b) {
  const auto ia = static_cast<std::int64_t>(std::bit_cast<std::uint64_t>(a));
  const auto ib = static_cast<std::int64_t>(std::bit_cast<std::uint64_t>(b));
  return ia > ib ? ia - ib : ib - ia;
}

}  // namespace

TEST(ReproducibleMath, ExpWithinTwoUlpOverItsRange) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> wide(-708.0, 0.0), narrow(-1.0, 0.0), tiny(-30.0, 0.0);
  std::int64_t worst = 0;
  for (int k = 0; k < 200000; ++k) {
    // Uniform over the range, over [-1, 0] (the film decays), and log-uniform down to 1e-30.
    for (const double x : {wide(rng), narrow(rng), -std::pow(10.0, tiny(rng))}) {
      const std::int64_t d = ulps(exp_nonpositive(x), std::exp(x));
      worst = std::max(worst, d);
      ASSERT_LE(d, 2) << "x = " << x;
    }
  }
  RecordProperty("worst_ulp", static_cast<int>(worst));
}

TEST(ReproducibleMath, ExpEdges) {
  EXPECT_EQ(exp_nonpositive(0.0), 1.0);
  EXPECT_EQ(exp_nonpositive(-0.0), 1.0);
  EXPECT_EQ(exp_nonpositive(-1e-300), 1.0);
  EXPECT_LE(ulps(exp_nonpositive(-708.0), std::exp(-708.0)), 2);
  EXPECT_EQ(exp_nonpositive(-708.5), 0.0);  // below the normal range: 0 (e^x < 2.3e-308)
  EXPECT_EQ(exp_nonpositive(-1e10), 0.0);
  // Near the reduction's boundaries, x = (k + 1/2) ln 2.
  for (int k = -1000; k <= 0; ++k) {
    const double x = (k - 0.5) * 0.6931471805599453;
    if (x < -708.0) continue;
    for (const double y : {std::nextafter(x, 0.0), x, std::nextafter(x, -1.0)})
      EXPECT_LE(ulps(exp_nonpositive(y), std::exp(y)), 2) << "x = " << y;
  }
}

TEST(ReproducibleMath, LogWithinTwoUlpOverThePositiveNormals) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> exponent(-307.0, 308.0), near_one(0.5, 2.0),
      ratio(0.1, 20.0);
  std::int64_t worst = 0;
  for (int k = 0; k < 200000; ++k) {
    // Every decade, about 1 (where ln x is small and cancellation threatens), and the films'
    // ratios d_ij / (2 (h + delta)).
    for (const double x : {std::pow(10.0, exponent(rng)), near_one(rng), ratio(rng)}) {
      const double got = log_positive(x), want = std::log(x);
      // Near x = 1 the result is small: compare in ulps of the result, as the library's
      // own error is in those units too.
      const std::int64_t d = ulps(got, want);
      worst = std::max(worst, d);
      ASSERT_LE(d, 2) << "x = " << x << " got " << got << " want " << want;
    }
  }
  RecordProperty("worst_ulp", static_cast<int>(worst));
}

TEST(ReproducibleMath, LogEdges) {
  EXPECT_EQ(log_positive(1.0), 0.0);
  EXPECT_EQ(log_positive(2.0), std::log(2.0));
  EXPECT_LE(ulps(log_positive(std::nextafter(1.0, 2.0)), std::log(std::nextafter(1.0, 2.0))), 2);
  EXPECT_LE(ulps(log_positive(std::nextafter(1.0, 0.0)), std::log(std::nextafter(1.0, 0.0))), 2);
  EXPECT_LE(ulps(log_positive(1.4142135623730951), std::log(1.4142135623730951)), 2);
  EXPECT_LE(ulps(log_positive(1.4142135623730954), std::log(1.4142135623730954)), 2);
  EXPECT_LE(ulps(log_positive(2.2250738585072014e-308), std::log(2.2250738585072014e-308)), 2);
  EXPECT_LE(ulps(log_positive(1.7976931348623157e308), std::log(1.7976931348623157e308)), 2);
}
