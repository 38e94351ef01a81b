// Pass 1 of the contact kernel (engine/touching_pairs.hpp): the touching pairs of a list, and
// the AVX-512 version against the scalar one, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <string>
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

/// Scalar and AVX-512 passes over [begin, end) of copies of one list: the same bits. Returns
/// the number of touching pairs.
std::size_t expect_same_bits(const PairList& list, std::size_t begin, std::size_t end,
                             const std::string& what) {
  PairList a = list, b = list;
  std::vector<std::uint32_t> ta(a.first.size()), tb(b.first.size());
  const TouchingPairs ra =
      find_touching_scalar(begin, end, a.first.data(), a.second.data(), a.x.data(), a.y.data(),
                           a.reach_squared.data(), a.lx, a.history.data(), ta.data());
  const TouchingPairs rb =
      find_touching_avx512(begin, end, b.first.data(), b.second.data(), b.x.data(), b.y.data(),
                           b.reach_squared.data(), b.lx, b.history.data(), tb.data());
  EXPECT_EQ(ra.count, rb.count) << what;
  if (ra.count != rb.count) return ra.count;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(ra.released), std::bit_cast<std::uint64_t>(rb.released))
      << what;
  // (The first difference only: one message, not one per pair.)
  for (std::size_t m = 0; m < ra.count; ++m)
    if (ta[m] != tb[m]) {
      ADD_FAILURE() << what << ": touching[" << m << "] " << ta[m] << " against " << tb[m];
      break;
    }
  for (std::size_t k = 0; k < a.history.size(); ++k)
    if (std::bit_cast<std::uint64_t>(a.history[k]) != std::bit_cast<std::uint64_t>(b.history[k])) {
      ADD_FAILURE() << what << ": history of pair " << k << " differs";
      break;
    }
  return ra.count;
}

/// A list as the neighbour list lays it out: rows of 0-4 pairs (i, j > i) by first grain,
/// ascending, over grains scattered in a small box so that about a third of the pairs touch;
/// now and then a run of grains without pairs, so that eight pairs span more than eight grains.
PairList rows_list(std::size_t n_grains, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PairList l;
  l.lx = 3.0;
  for (std::size_t i = 0; i < n_grains; ++i) {
    l.x.push_back(l.lx * u(rng));
    l.y.push_back(3.0 * u(rng));
    l.radius.push_back(0.25 + 0.5 * u(rng));
  }
  for (std::uint32_t i = 0; i + 1 < n_grains; ++i) {
    if (u(rng) < 0.05) i += 10;  // a gap in the rows
    const int row = static_cast<int>(5 * u(rng));
    std::vector<std::uint32_t> js;
    for (int r = 0; r < row && i + 1 < n_grains; ++r)
      js.push_back(i + 1 + static_cast<std::uint32_t>(u(rng) * (n_grains - i - 1)));
    std::sort(js.begin(), js.end());
    js.erase(std::unique(js.begin(), js.end()), js.end());
    for (std::uint32_t j : js) {
      l.first.push_back(i);
      l.second.push_back(j);
      l.history.push_back(u(rng) < 0.5 ? u(rng) : 0.0);
      const double reach = l.radius[i] + l.radius[j];
      l.reach_squared.push_back(reach * reach);
    }
  }
  return l;
}

TEST(TouchingPairs, Avx512GivesTheScalarBitsOnEveryLengthAndOffset) {
  if (!touching_avx512_available()) GTEST_SKIP() << "no AVX-512 on this CPU";
  for (unsigned seed = 1; seed <= 20; ++seed) {
    PairList a = random_list(300 + seed, seed);
    // A NaN position (a diverged grain) touches in both.
    if (seed % 4 == 0) a.x[2 * seed] = std::numeric_limits<double>::quiet_NaN();
    const std::size_t count =
        expect_same_bits(a, seed % 9, a.first.size() - seed % 5, "seed " + std::to_string(seed));
    if (seed % 4 == 0) {
      EXPECT_GE(count, 1u);
    }
  }
}

TEST(TouchingPairs, Avx512GivesTheScalarBitsOnRowsOfTheNeighbourList) {
  // The AVX-512 pass loads the first grains of eight pairs that lie within eight consecutive
  // grains instead of gathering them: rows as the list has them exercise both branches, and
  // pairs out of order that the lane-by-lane check must send to the gathers.
  if (!touching_avx512_available()) GTEST_SKIP() << "no AVX-512 on this CPU";
  std::size_t touching = 0, pairs = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    PairList l = rows_list(200 + 7 * seed, seed);
    if (seed % 5 == 0) l.y[3 * seed] = std::numeric_limits<double>::quiet_NaN();
    if (seed % 3 == 0) {  // not the list's order: pairs swapped with one 50 places on, so
      // that eight pairs can start and end in one row with a far grain between
      for (std::size_t a = 10; a + 50 < l.first.size(); a += 37) {
        for (auto* v : {&l.first, &l.second}) std::swap((*v)[a], (*v)[a + 50]);
        for (auto* v : {&l.history, &l.reach_squared}) std::swap((*v)[a], (*v)[a + 50]);
      }
    }
    touching +=
        expect_same_bits(l, seed % 9, l.first.size() - seed % 5, "seed " + std::to_string(seed));
    pairs += l.first.size();
  }
  EXPECT_GT(touching, pairs / 10);  // touching and open pairs both common
  EXPECT_LT(touching, pairs * 9 / 10);
}
