#pragma once
// exp and log in plain IEEE arithmetic (adds, multiplies, one divide, integer bit operations),
// for loops that must vectorise: GCC vectorises no call to std::exp or std::log without
// -ffast-math, and its vector library would give other bits than the scalar one, and other bits
// again on another vector width. These are the same operations in every SIMD clone and on every
// machine (the project builds with -ffp-contract=off): the same bits everywhere.
// Accuracy (tests/unit/test_reproducible_math.cpp, 6 x 10^5 arguments each): exp within 1 ulp
// of std::exp, log within 2 ulp of std::log.
#include <bit>
#include <cstdint>

namespace densus {

/// e^x for x <= 0; 0 for x < -708 (e^-708 ~ 3e-308, the smallest normal range). Cody-Waite
/// reduction x = k ln2 + r, |r| <= ln2/2, then e^r by its Taylor series to r^13 (truncation
/// below 1e-17 relative) and 2^k from the exponent bits.
[[gnu::always_inline]] inline double exp_nonpositive(double x) {
  constexpr double inv_ln2 = 1.4426950408889634;
  constexpr double ln2_hi = 6.93147180369123816490e-01;  // 32 bits: k ln2_hi is exact
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  constexpr double shift = 6755399441055744.0;  // 1.5 * 2^52: x + shift rounds x to an integer
  const bool underflow = x < -708.0;
  const double xc = underflow ? -708.0 : x;
  const double t = xc * inv_ln2 + shift;
  const double k = t - shift;  // round(x / ln2), exactly
  const double r = (xc - k * ln2_hi) - k * ln2_lo;
  double p = 1.0 / 6227020800.0;  // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // 2^k: k sits in the low bits of t (the shift fixed its exponent), k + 1023 is the biased
  // exponent of 2^k, normal for k >= -1022.
  const std::int64_t ki = static_cast<std::int64_t>(std::bit_cast<std::uint64_t>(t) -
                                                    std::bit_cast<std::uint64_t>(shift));
  const double scale = std::bit_cast<double>(static_cast<std::uint64_t>(ki + 1023) << 52);
  return underflow ? 0.0 : p * scale;
}

/// ln x for a positive normal x (no check: 0, negatives, subnormals, inf and NaN give garbage).
/// x = 2^e m with m in [sqrt(1/2), sqrt(2)), ln m = 2 atanh(s), s = (m - 1)/(m + 1), |s| <= 0.172,
/// by its series to s^21 (truncation below 1e-17 relative).
[[gnu::always_inline]] inline double log_positive(double x) {
  constexpr double ln2_hi = 6.93147180369123816490e-01;
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  constexpr std::uint64_t mantissa = 0x000fffffffffffffull, one = 0x3ff0000000000000ull;
  constexpr double two52 = 4503599627370496.0;  // 2^52
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  // The biased exponent E as a double, from the bits of 2^52 + E.
  const double biased = std::bit_cast<double>((bits >> 52) | 0x4330000000000000ull) - two52;
  double m = std::bit_cast<double>((bits & mantissa) | one);  // in [1, 2)
  const bool high = m > 1.4142135623730951;
  m = high ? 0.5 * m : m;
  const double e = biased - (high ? 1022.0 : 1023.0);
  const double s = (m - 1.0) / (m + 1.0), z = s * s;
  double q = 1.0 / 21.0;
  q = q * z + 1.0 / 19.0;
  q = q * z + 1.0 / 17.0;
  q = q * z + 1.0 / 15.0;
  q = q * z + 1.0 / 13.0;
  q = q * z + 1.0 / 11.0;
  q = q * z + 1.0 / 9.0;
  q = q * z + 1.0 / 7.0;
  q = q * z + 1.0 / 5.0;
  q = q * z + 1.0 / 3.0;
  const double log_m = 2.0 * s + 2.0 * s * (z * q);
  return e * ln2_hi + (log_m + e * ln2_lo);
}

}  // namespace densus
