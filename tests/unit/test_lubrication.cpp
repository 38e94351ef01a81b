// Lubrication films (PRL Eqs. 2-3): coefficients, cutoff, the regularised approach law against
// its ODE, momentum conservation, exact energy accounting and stability at any viscosity.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/lubrication.hpp"
#include "engine/rng.hpp"
#include "engine/units.hpp"
#include "tests/support/free_grains.hpp"

using namespace densus;

TEST(Lubrication, CoefficientsFollowThePaperAndVanishBeyondCutoff) {
  LubricationParams p;
  p.viscosity = 2.0;
  const double ri = 0.4, rj = 0.6, dij = 2 * 0.8 * 1.2 / 2.0;
  for (double h : {0.0, 0.01, 0.1, 0.3, 0.49}) {
    const auto a = film_coefficients(p, ri, rj, h);
    EXPECT_NEAR(a.normal, 3.0 / 8.0 * pi * 2.0 * dij / (h + 0.05), 1e-12);
    EXPECT_NEAR(a.tangential, std::max(0.0, 0.5 * pi * 2.0 * std::log(dij / (2 * (h + 0.05)))),
                1e-12);
  }
  const auto beyond = film_coefficients(p, ri, rj, 0.5 * (ri + rj) + 1e-9);
  EXPECT_EQ(beyond.normal, 0.0);
  EXPECT_EQ(beyond.tangential, 0.0);
  const auto closed = film_coefficients(p, ri, rj, -0.01);  // overlap: film closed at h = 0
  EXPECT_EQ(closed.normal, film_coefficients(p, ri, rj, 0.0).normal);
}

namespace {
/// Two unit grains on the x axis with a gap h0, pushed together by F each.
Scene pair_scene(double h0, double v_close) {
  Scene s = scenes::free_grains(50.0);
  s.particles.add(10.0, 5.0, 1.0, Kind::bulk);
  s.particles.add(11.0 + h0, 5.0, 1.0, Kind::bulk);
  s.particles.vx = {0.5 * v_close, -0.5 * v_close};
  s.particles.bulk_begin = 0;
  s.particles.bulk_end = 2;
  s.forces.resize(2);
  return s;
}

/// h'' = -(2/m)(F + a(h) h'), the regularised film law for the pair (RK4, fine steps).
double ode_gap(const LubricationParams& lp, double m, double force, double h0, double v0,
               double t_end) {
  auto acc = [&](double h, double hd) {
    return -(2.0 / m) * (force + film_coefficients(lp, 0.5, 0.5, h).normal * hd);
  };
  double h = h0, hd = -v0;
  const int n = 200000;
  const double dt = t_end / n;
  for (int k = 0; k < n; ++k) {
    const double k1h = hd, k1v = acc(h, hd);
    const double k2h = hd + 0.5 * dt * k1v, k2v = acc(h + 0.5 * dt * k1h, hd + 0.5 * dt * k1v);
    const double k3h = hd + 0.5 * dt * k2v, k3v = acc(h + 0.5 * dt * k2h, hd + 0.5 * dt * k2v);
    const double k4h = hd + dt * k3v, k4v = acc(h + dt * k3h, hd + dt * k3v);
    h += dt / 6 * (k1h + 2 * k2h + 2 * k3h + k4h);
    hd += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  return h;
}
}  // namespace

TEST(Lubrication, ApproachUnderConstantForceFollowsTheOde) {
  LubricationParams lp;
  lp.viscosity = 1.0;
  const double force = 1.0, h0 = 0.4, t_end = 2.0, dt = 1e-4;
  Scene s = pair_scene(h0, 0.0);
  Lubrication lub(lp);
  const double m = s.particles.mass[0];
  double px_max = 0.0;
  for (int k = 0; k < static_cast<int>(t_end / dt); ++k) {
    // Kick with the constant force, drift, then the films (the splitting the step uses).
    s.particles.vx[0] += force / m * dt;
    s.particles.vx[1] -= force / m * dt;
    for (int i : {0, 1}) s.particles.x[i] += s.particles.vx[i] * dt;
    lub.relax(s, dt);
    px_max = std::max(px_max, std::abs(m * (s.particles.vx[0] + s.particles.vx[1])));
  }
  const double h_sim = s.particles.x[1] - s.particles.x[0] - 1.0;
  const double h_ode = ode_gap(lp, m, force, h0, 0.0, t_end);
  EXPECT_GT(h0 - h_ode, 0.1);  // the films slowed but did not stop the approach
  EXPECT_NEAR(h_sim, h_ode, 0.01 * (h0 - h_ode));
  EXPECT_LT(px_max, 1e-12);  // equal and opposite impulses
}

TEST(Lubrication, NoForceBeyondTheCutoff) {
  LubricationParams lp;
  lp.viscosity = 10.0;
  Scene s = pair_scene(0.5 + 1e-6, 1.0);  // cutoff (d_i + d_j)/4 = 0.5
  Lubrication lub(lp);
  const double v0 = s.particles.vx[0];
  EXPECT_EQ(lub.relax(s, 1e-3), 0.0);
  EXPECT_EQ(s.particles.vx[0], v0);
}

TEST(Lubrication, StableAndExactlyAccountedAtAnyViscosity) {
  for (double eta : {1.0, 1e3}) {
    for (double delta : {0.05, 1e-3}) {
      LubricationParams lp;
      lp.viscosity = eta;
      lp.delta = delta;
      Scene s = scenes::free_grains(20.0);
      Rng rng(4);
      scenes::add_random_grains(s, rng, 150, 0, 20, 0, 10);
      s.particles.bulk_end = s.particles.size();
      s.forces.resize(s.particles.size());
      Lubrication lub(lp);
      const double e0 = kinetic_energy(s);
      double dissipated = 0.0;
      for (int k = 0; k < 200; ++k) dissipated += lub.relax(s, 2e-4);  // contact-limited dt
      const double e1 = kinetic_energy(s);
      EXPECT_TRUE(std::isfinite(e1));
      EXPECT_LE(e1, e0);
      EXPECT_GT(lub.active_pairs(), 10u);
      EXPECT_NEAR(e0 - e1, dissipated, 1e-10 * e0) << "eta=" << eta << " delta=" << delta;
    }
  }
}

TEST(Lubrication, RotationOptionDecidesWhatShearsTheFilm) {
  LubricationParams lp;
  lp.viscosity = 1.0;
  // Two grains side by side (gap along x), counter-rotating so their facing surfaces move
  // together along y: a rolling pair. With surface velocities, no film shear.
  auto rolling = [&](bool rotation) {
    lp.include_rotation = rotation;
    Scene s = pair_scene(0.05, 0.0);
    s.particles.vx = {0.0, 0.0};
    s.particles.omega = {1.0, -1.0};
    Lubrication lub(lp);
    return lub.relax(s, 1e-3);
  };
  EXPECT_NEAR(rolling(true), 0.0, 1e-15);
  EXPECT_EQ(rolling(false), 0.0);  // centre velocities equal: no force either
  // Sliding pair: same centres, co-rotating, surfaces slide: damped only with rotation on.
  auto sliding = [&](bool rotation) {
    lp.include_rotation = rotation;
    Scene s = pair_scene(0.05, 0.0);
    s.particles.vx = {0.0, 0.0};
    s.particles.omega = {1.0, 1.0};
    Lubrication lub(lp);
    return lub.relax(s, 1e-3);
  };
  EXPECT_GT(sliding(true), 0.0);
  EXPECT_EQ(sliding(false), 0.0);
}
