// Pass 1 of the contact kernel (engine/touching_pairs.hpp): the touching pairs of a list, and
// the AVX-512 version against the scalar one, bit for bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "engine/touching_pairs.hpp"

using namespace densus::detail;

namespace {

/// Random grains in a period of 10 d, with pairs at every kind of distance: touching, just
/// apart, exactly at contact, across the seam; springs nonzero on about half the pairs.
struct PairList {
  std::vector<double> x, y, radius, history, reach_squared;
  std::vector<std::uint32_t> first, second;
  double lx = 10.0;
};

PairList random_list(std::size_t n_pairs, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PairList l;
  for (std::size_t k = 0; k < n_pairs; ++k) {
    const double ri = 0.25 + 0.5 * u(rng), rj = 0.25 + 0.5 * u(rng);
    const double angle = 2.0 * M_PI * u(rng);
    double dist = (ri + rj) * (0.9 + 0.2 * u(rng));
    if (k % 7 == 0) dist = ri + rj;  // at contact exactly, up to the rounding of the cos
    double xi = u(rng) * 10.0;
    const double x0 = k % 5 == 0 ? 0.1 * u(rng) : l.lx * u(rng);  // near the seam too
    const std::uint32_t i = static_cast<std::uint32_t>(l.x.size());
    l.x.push_back(x0);
    l.y.push_back(5.0 * u(rng));
    l.radius.push_back(ri);
    double xj = x0 + dist * std::cos(angle);
    xj -= l.lx * std::floor(xj / l.lx);  // folded into [0, lx)
    l.x.push_back(xj);
    l.y.push_back(l.y.back() + dist * std::sin(angle));
    l.radius.push_back(rj);
    l.first.push_back(i);
    l.second.push_back(i + 1);
    l.history.push_back(k % 2 ? xi : 0.0);
    l.reach_squared.push_back((ri + rj) * (ri + rj));
  }
  return l;
}

}  // namespace

TEST(TouchingPairs, ScalarFindsExactlyTheOverlappingPairsAndForgetsTheOpenSprings) {
  PairList l = random_list(1000, 1);
  const std::vector<double> before = l.history;
  std::vector<std::uint32_t> touching(l.first.size());
  const TouchingPairs r = find_touching_scalar(0, l.first.size(), l.first.data(),
                                               l.second.data(), l.x.data(), l.y.data(),
                                               l.reach_squared.data(), l.lx, l.history.data(),
                                               touching.data());
  std::size_t count = 0, opened = 0;
  double released = 0.0;
  for (std::size_t k = 0; k < l.first.size(); ++k) {
    const std::uint32_t i = l.first[k], j = l.second[k];
    double dx = l.x[i] - l.x[j];
    dx -= l.lx * std::round(dx / l.lx);
    const double dy = l.y[i] - l.y[j], reach = l.radius[i] + l.radius[j];
    if (dx * dx + dy * dy < reach * reach) {
      ASSERT_LT(count, r.count);
      EXPECT_EQ(touching[count++], k);
      EXPECT_EQ(l.history[k], before[k]);
    } else {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(l.history[k]), 0u);  // +0 exactly
      released += before[k] * before[k];
      opened += before[k] != 0.0;
    }
  }
  EXPECT_EQ(r.count, count);
  EXPECT_GT(count, 200u);
  EXPECT_GT(opened, 100u);
  EXPECT_EQ(r.released, released);
}

TEST(TouchingPairs, Avx512GivesTheScalarBitsOnEveryLengthAndOffset) {
  if (!touching_avx512_available()) GTEST_SKIP() << "no AVX-512 on this CPU";
  for (unsigned seed = 1; seed <= 20; ++seed) {
    PairList a = random_list(300 + seed, seed);
    // A NaN position (a diverged grain) touches in both.
    if (seed % 4 == 0) a.x[2 * seed] = std::numeric_limits<double>::quiet_NaN();
    PairList b = a;
    const std::size_t begin = seed % 9, end = a.first.size() - seed % 5;
    std::vector<std::uint32_t> ta(a.first.size()), tb(b.first.size());
    const TouchingPairs ra =
        find_touching_scalar(begin, end, a.first.data(), a.second.data(), a.x.data(),
                             a.y.data(), a.reach_squared.data(), a.lx, a.history.data(), ta.data());
    const TouchingPairs rb =
        find_touching_avx512(begin, end, b.first.data(), b.second.data(), b.x.data(),
                             b.y.data(), b.reach_squared.data(), b.lx, b.history.data(), tb.data());
    ASSERT_EQ(ra.count, rb.count) << "seed " << seed;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(ra.released),
              std::bit_cast<std::uint64_t>(rb.released));
    for (std::size_t m = 0; m < ra.count; ++m) ASSERT_EQ(ta[m], tb[m]) << "seed " << seed;
    for (std::size_t k = 0; k < a.history.size(); ++k)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.history[k]),
                std::bit_cast<std::uint64_t>(b.history[k]));
    if (seed % 4 == 0) {
      EXPECT_GE(ra.count, 1u);
    }
  }
}
