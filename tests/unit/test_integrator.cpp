// Velocity Verlet with elastic frictionless contacts: energy conservation, second order,
// Newton's third law, momentum and angular momentum balance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/preparation.hpp"
#include "engine/rng.hpp"
#include "tests/support/free_grains.hpp"
#include "tests/support/momentum_balance.hpp"

using namespace densus;

namespace {

/// A dense gas of grains between two walls, confined by the pressure on the top wall.
Scene confined_gas(std::uint64_t seed) {
  CellParams cp;
  cp.n_grains = 120;
  cp.seed = seed;
  Scene s = make_shear_cell(cp);
  // Compact start so that grains collide often.
  return s;
}

/// Energy of the closed system: grains, top wall, contact springs and the load's potential.
double total_energy(const Scene& s, const LudingParams& c) {
  const WallBody& top = s.walls.top;
  return kinetic_energy(s) + 0.5 * top.mass * top.vy * top.vy + contact_elastic_energy(s, c) +
         s.walls.pressure * s.box.lx * top.y;
}
}  // namespace

TEST(Integrator, ElasticFrictionlessConservesEnergy) {
  const LudingParams c = scenes::elastic(1e4);
  Scene s = confined_gas(11);
  s.dt = contact_limited_dt(c, 0.5, 1.0 / 50);
  StepPipeline pipeline = scenes::contacts_only(c);
  s.neighbours.build(s.particles, s.box);
  compute_forces(s, pipeline);
  const double e0 = total_energy(s, c);
  double worst = 0.0, ke_max = 0.0;
  for (int k = 0; k < 100000; ++k) {
    advance(s, pipeline);
    if (k % 100 == 0) {
      worst = std::max(worst, std::abs(total_energy(s, c) - e0));
      ke_max = std::max(ke_max, kinetic_energy(s));
    }
  }
  // Verlet's energy error stays bounded, O((omega_0 dt)^2) ~ 1e-2 of the energy in the
  // colliding contacts, far less of the kinetic energy the falling wall feeds the gas.
  printf("energy drift %g of max kinetic %g\n", worst, ke_max);
  EXPECT_LT(worst, 1e-3 * ke_max);
  EXPECT_GT(pipeline.find<ContactForces>()->contacts + s.neighbours.builds(), 10u);
}

TEST(Integrator, SecondOrderInTimeStep) {
  // Same initial state, integrated to the same time with dt, dt/2, dt/4 and a fine reference.
  const LudingParams c = scenes::elastic(1e3);
  auto run = [&](double dt, double t_end) {
    Scene s = scenes::free_grains(50.0);
    Rng rng(5);
    for (int k = 0; k < 6; ++k) {
      s.particles.add(10.0 + 0.98 * k, 5.0 + 0.3 * std::sin(k), 1.0, Kind::bulk);
      s.particles.vx.back() = rng.uniform(-1, 1);
      s.particles.vy.back() = rng.uniform(-1, 1);
    }
    s.dt = dt;
    StepPipeline pipeline = scenes::contacts_only(c);
    scenes::finish(s, pipeline);
    const int steps = static_cast<int>(std::lround(t_end / dt));
    for (int k = 0; k < steps; ++k) advance(s, pipeline);
    return s.particles;
  };
  // dt divides t_end exactly, so every run ends at the same time.
  const double t_end = 0.4;
  const double dt = t_end / std::ceil(t_end / contact_limited_dt(c, 1.0, 1.0 / 20));
  const Particles ref = run(dt / 512, t_end);
  auto error = [&](const Particles& p) {
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      e = std::max(e, std::hypot(p.x[i] - ref.x[i], p.y[i] - ref.y[i]));
    return e;
  };
  // Contact onsets make single halvings irregular (error terms change sign), so the order is
  // the least-squares slope of log(error) against log(dt) over six halvings.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const int levels = 6;
  for (int k = 0; k < levels; ++k) {
    const double lx = -k * std::log(2.0), ly = std::log(error(run(dt / (1 << k), t_end)));
    sx += lx; sy += ly; sxx += lx * lx; sxy += lx * ly;
  }
  const double order = (levels * sxy - sx * sy) / (levels * sxx - sx * sx);
  EXPECT_NEAR(order, 2.0, 0.2);
}

TEST(Integrator, NewtonThirdLawAndMomentumBalance) {
  scenes::expect_newton_third_law(Threads{});  // one thread: the serial step
}

TEST(Integrator, SpatialSortKeepsThePhysics) {
  // A dense random cluster of sort_min_grains free grains, advanced twice from the same state
  // built sort_every_builds times (a) or once more (b): a's next rebuild renumbers the grains
  // in cell order, with contact history to carry; b's does not. The grains, matched by their
  // (distinct, random) radii, must follow the same trajectories up to the round-off of the
  // reordered force sums, and a's list must equal brute force after the sort.
  const LudingParams c = luding_from_restitution(1e4, 0.5, 0.4);
  const std::size_t n = NeighbourList::sort_min_grains;
  auto make = [&] {
    Scene s = scenes::free_grains(400.0);
    Rng rng(21);
    scenes::add_random_grains(s, rng, n, 10, 390, 0, 14);
    s.particles.bulk_begin = 0;
    s.particles.bulk_end = n;
    s.forces.resize(n);
    s.dt = 1e-4;
    return s;
  };
  Scene a = make(), b = make();
  StepPipeline pa = scenes::contacts_only(c), pb = scenes::contacts_only(c);
  for (std::size_t k = 0; k < NeighbourList::sort_every_builds; ++k) {
    a.neighbours.build(a.particles, a.box);
    b.neighbours.build(b.particles, b.box);
  }
  b.neighbours.build(b.particles, b.box);
  compute_forces(a, pa);
  compute_forces(b, pb);
  int steps = 0;
  for (; a.neighbours.builds() == NeighbourList::sort_every_builds || steps < 20; ++steps) {
    ASSERT_LT(steps, 5000) << "no rebuild";
    advance(a, pa);
    advance(b, pb);
  }
  EXPECT_LT(b.neighbours.builds(), 2 * NeighbourList::sort_every_builds);  // b never sorted
  EXPECT_GT(pa.find<ContactForces>()->contacts, n / 4);  // a dense cluster: many contacts
  EXPECT_EQ(pa.find<ContactForces>()->contacts, pb.find<ContactForces>()->contacts);
  std::size_t renumbered = 0;
  for (std::size_t i = 0; i < n; ++i) renumbered += a.particles.radius[i] != b.particles.radius[i];
  EXPECT_GT(renumbered, n / 2);
  auto by_radius = [](const Particles& p) {
    std::vector<std::size_t> idx(p.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](auto u, auto v) { return p.radius[u] < p.radius[v]; });
    return idx;
  };
  const auto ia = by_radius(a.particles), ib = by_radius(b.particles);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = ia[k], j = ib[k];
    ASSERT_EQ(a.particles.radius[i], b.particles.radius[j]);
    EXPECT_NEAR(a.particles.x[i], b.particles.x[j], 1e-12);
    EXPECT_NEAR(a.particles.y[i], b.particles.y[j], 1e-12);
    EXPECT_NEAR(a.particles.vx[i], b.particles.vx[j], 1e-9);
    EXPECT_NEAR(a.particles.vy[i], b.particles.vy[j], 1e-9);
    EXPECT_NEAR(a.particles.omega[i], b.particles.omega[j], 1e-9);
  }
  auto expected = brute_force_pairs(a.particles, a.box, a.neighbours.skin());
  std::sort(expected.begin(), expected.end());
  a.neighbours.build(a.particles, a.box);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> got;
  for (std::size_t k = 0; k < a.neighbours.size(); ++k)
    got.emplace_back(a.neighbours.first[k], a.neighbours.second[k]);
  EXPECT_EQ(got, expected);
}
