// The Verlet list equals brute force on random polydisperse configurations, periodic images
// and wall grains included, and the tangential history survives rebuilds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/neighbour_list.hpp"
#include "engine/rng.hpp"

using namespace densus;

static Particles random_cell(Rng& rng, std::size_t n, double lx, double h) {
  Particles p;
  for (double x = 0.0; x < lx - 1.0; x += 1.0) p.add(x + 0.5, 0.0, 1.0, Kind::bottom_wall);
  p.bulk_begin = p.size();
  for (std::size_t k = 0; k < n; ++k)
    p.add(rng.uniform(0.0, lx), rng.uniform(0.0, h), rng.uniform(0.5, 1.5), Kind::bulk);
  p.bulk_end = p.size();
  for (double x = 0.0; x < lx - 1.0; x += 1.0) p.add(x + 0.5, h, 1.0, Kind::top_wall);
  return p;
}

TEST(NeighbourList, EqualsBruteForce) {
  Rng rng(7);
  std::size_t periodic_pairs = 0;
  for (double lx : {3.0, 5.0, 12.0, 31.7}) {
    for (int trial = 0; trial < 5; ++trial) {
      const Box box{lx};
      const Particles p = random_cell(rng, 20 + 30 * trial, lx, 10.0);
      NeighbourList nl(0.2);
      nl.build(p, box);
      auto expected = brute_force_pairs(p, box, 0.2);
      std::vector<std::pair<std::uint32_t, std::uint32_t>> got;
      for (std::size_t k = 0; k < nl.size(); ++k) got.emplace_back(nl.first[k], nl.second[k]);
      std::sort(expected.begin(), expected.end());
      std::sort(got.begin(), got.end());
      ASSERT_EQ(got, expected) << "lx=" << lx << " trial=" << trial;
      periodic_pairs += std::count_if(got.begin(), got.end(), [&](auto q) {
        return std::abs(p.x[q.first] - p.x[q.second]) > 0.5 * lx;
      });
      for (auto [i, j] : got) EXPECT_TRUE(p.is_bulk(i) || p.is_bulk(j));
    }
  }
  EXPECT_GT(periodic_pairs, 10u);  // periodic images are really exercised
}

TEST(NeighbourList, HistorySurvivesRebuild) {
  Rng rng(3);
  const Box box{20.0};
  Particles p = random_cell(rng, 200, 20.0, 15.0);
  NeighbourList nl(0.3);
  nl.build(p, box);
  for (std::size_t k = 0; k < nl.size(); ++k) nl.history[k] = nl.first[k] * 1000.0 + nl.second[k];
  // Small moves: every pair that stays listed keeps its value; new pairs start at zero.
  for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) p.x[i] = box.fold_x(p.x[i] + 0.05);
  EXPECT_FALSE(nl.needs_rebuild(p, box));
  for (std::size_t i = p.bulk_begin; i < p.bulk_end; i += 2) p.y[i] += 0.2;
  EXPECT_TRUE(nl.needs_rebuild(p, box));
  nl.build(p, box);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < nl.size(); ++k) {
    const double tag = nl.first[k] * 1000.0 + nl.second[k];
    EXPECT_TRUE(nl.history[k] == tag || nl.history[k] == 0.0);
    kept += (nl.history[k] == tag);
  }
  EXPECT_GT(kept, nl.size() / 2);
}

TEST(NeighbourList, RenumberFollowsTheGrains) {
  // A permutation of the bulk grains: the renumbered list is the list of the renumbered
  // particles, history included, in the list's order; the next build carries it on.
  Rng rng(5);
  const Box box{20.0};
  Particles p = random_cell(rng, 300, 20.0, 15.0);
  NeighbourList nl(0.3);
  nl.build(p, box);
  for (std::size_t k = 0; k < nl.size(); ++k)
    nl.history[k] = p.radius[nl.first[k]] * p.radius[nl.second[k]];
  const std::vector<std::uint32_t> order = spatial_order(p, box, 1.8);
  ASSERT_EQ(order.size(), p.bulk_end - p.bulk_begin);
  std::vector<std::uint32_t> new_index(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) new_index[i] = static_cast<std::uint32_t>(i);
  for (std::size_t k = 0; k < order.size(); ++k)
    new_index[order[k]] = static_cast<std::uint32_t>(p.bulk_begin + k);
  std::vector<std::uint32_t> seen(new_index);  // a permutation of the bulk range
  std::sort(seen.begin(), seen.end());
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(seen[i], i);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < p.size(); ++i) moved += new_index[i] != i;
  EXPECT_GT(moved, 100u);  // random placement: the cell order really renumbers
  // Cell order: 11 equal columns along x first (the cell is wider than tall here).
  auto column = [&](std::uint32_t i) { return std::floor(p.x[i] / (20.0 / 11)); };
  for (std::size_t k = 1; k < order.size(); ++k)
    EXPECT_LE(column(order[k - 1]), column(order[k]));

  p.permute_bulk(order);
  nl.renumber(new_index);
  auto expected = brute_force_pairs(p, box, 0.3);
  std::sort(expected.begin(), expected.end());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> got;
  for (std::size_t k = 0; k < nl.size(); ++k) {
    got.emplace_back(nl.first[k], nl.second[k]);
    EXPECT_EQ(nl.history[k], p.radius[nl.first[k]] * p.radius[nl.second[k]]);
  }
  EXPECT_EQ(got, expected);  // same pairs, and already in the list's (first, second) order
  EXPECT_FALSE(nl.needs_rebuild(p, box));  // the build positions followed the grains
  nl.build(p, box);
  for (std::size_t k = 0; k < nl.size(); ++k)
    EXPECT_EQ(nl.history[k], p.radius[nl.first[k]] * p.radius[nl.second[k]]);
}

TEST(NeighbourList, ReachSquaredIsEveryPairsSumOfRadiiSquared) {
  // Pass 1 of the contact kernel loads (r_i + r_j)^2 per pair: it must be the pair's own after
  // a build (one thread or two), a renumbering and a restore, to the bit.
  Rng rng(11);
  const Box box{20.0};
  Particles p = random_cell(rng, 300, 20.0, 15.0);
  auto check = [&](NeighbourList& nl, const char* when) {
    const double* reach = nl.reach_squared(p);
    for (std::size_t k = 0; k < nl.size(); ++k) {
      const double r = p.radius[nl.first[k]] + p.radius[nl.second[k]];
      ASSERT_EQ(reach[k], r * r) << when << ", pair " << k;
    }
  };
  NeighbourList nl(0.3), threaded(0.3);
  nl.build(p, box);
  ASSERT_GT(nl.size(), 300u);
  check(nl, "build");
  threaded.build(p, box, 2);
  check(threaded, "build on 2 threads");
  const std::vector<std::uint32_t> order = spatial_order(p, box, 1.8);
  std::vector<std::uint32_t> new_index(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) new_index[i] = static_cast<std::uint32_t>(i);
  for (std::size_t k = 0; k < order.size(); ++k)
    new_index[order[k]] = static_cast<std::uint32_t>(p.bulk_begin + k);
  p.permute_bulk(order);
  nl.renumber(new_index);
  check(nl, "renumber");
  NeighbourList restored(0.3);
  restored.restore(nl.first, nl.second, nl.history, nl.x_built(), nl.y_built(), nl.builds());
  check(restored, "restore");
}

#include "engine/walls.hpp"

TEST(Walls, GrainsStayInTheBoxAfterManyPeriods) {
  // The wall body's shift grows as V t; its grains must still be folded into [0, L_x).
  Particles p;
  const Box box{10.0};
  for (int k = 0; k < 10; ++k) p.add(k + 0.5, 0.0, 1.0, Kind::bottom_wall);
  Walls w;
  std::vector<std::uint32_t> grains(10);
  for (int k = 0; k < 10; ++k) grains[k] = k;
  w.bottom = make_wall(p, grains, 0.0, 1.0);
  for (double shift : {-1234.56, -25.0, 3.7, 77.7, 1e6 + 0.3}) {
    w.bottom.x = shift;
    w.place_grains(p, box);
    for (int k = 0; k < 10; ++k) {
      EXPECT_GE(p.x[k], 0.0);
      EXPECT_LT(p.x[k], box.lx);
      const double expected = std::fmod(std::fmod(k + 0.5 + shift, 10.0) + 10.0, 10.0);
      EXPECT_NEAR(p.x[k], expected, 1e-9);
    }
  }
}
