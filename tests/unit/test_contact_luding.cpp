// Luding's contact law against its closed forms (PRL "Numerical model" (i), SM parameters).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/contact_luding.hpp"
#include "engine/units.hpp"
#include "tests/support/free_grains.hpp"

using namespace densus;

TEST(ContactLaw, PaperDampingGivesPaperRestitution) {
  const double m12 = reduced_mass(1.0, 1.0);
  EXPECT_NEAR(m12, pi / 8.0, 1e-14);
  EXPECT_NEAR(restitution(1e3, 1.33, m12), 0.90, 0.005);
  EXPECT_NEAR(restitution(1e4, 4.20, m12), 0.90, 0.005);
  EXPECT_NEAR(restitution(1e3, 23.43, m12), 0.10, 0.005);
  const LudingParams c = luding_from_restitution(1e3, 0.9, 0.4);
  EXPECT_NEAR(c.beta_n, 1.33, 0.01);
  EXPECT_NEAR(c.beta_t, 0.94, 0.01);
  EXPECT_DOUBLE_EQ(c.kt, 0.5e3);
}

/// Head-on collision of two grains; returns {restitution, contact duration} as simulated.
static std::pair<double, double> collide(const LudingParams& c, double d1, double d2,
                                         double dt) {
  Scene s = scenes::free_grains(100.0);
  s.particles.add(10.0, 5.0, d1, Kind::bulk);
  s.particles.add(10.0 + 0.5 * (d1 + d2) + 0.01, 5.0, d2, Kind::bulk);
  s.particles.vx = {0.5, -0.5};
  s.dt = dt;
  StepPipeline pipeline = scenes::contacts_only(c);
  scenes::finish(s, pipeline);
  double t_touch = -1.0, t_release = -1.0;
  for (int k = 0; k < 1000000 && t_release < 0.0; ++k) {
    const double gap_before = s.particles.x[1] - s.particles.x[0] - 0.5 * (d1 + d2);
    advance(s, pipeline);
    const double gap = s.particles.x[1] - s.particles.x[0] - 0.5 * (d1 + d2);
    // Linear interpolation of the crossing times within the step.
    if (gap_before > 0.0 && gap <= 0.0) t_touch = s.time - dt * gap / (gap - gap_before);
    if (t_touch >= 0.0 && gap_before <= 0.0 && gap > 0.0)
      t_release = s.time - dt * gap / (gap - gap_before);
  }
  const double e = (s.particles.vx[1] - s.particles.vx[0]) / 1.0;
  return {e, t_release - t_touch};
}

TEST(ContactLaw, HeadOnCollisionMatchesClosedForm) {
  for (double kn : {1e3, 1e4})
    for (double e : {0.1, 0.5, 0.9}) {
      const LudingParams c = luding_from_restitution(kn, e, 0.4);
      const double m12 = reduced_mass(1.0, 1.0);
      const double tc = contact_time(kn, c.beta_n, m12);
      const auto [e_sim, tc_sim] = collide(c, 1.0, 1.0, tc / 200.0);
      EXPECT_NEAR(e_sim, e, 0.01 * e) << "kn=" << kn << " e=" << e;
      EXPECT_NEAR(tc_sim, tc, 0.01 * tc) << "kn=" << kn << " e=" << e;
    }
}

TEST(ContactLaw, PolydispersePairFollowsItsReducedMass) {
  // beta_n is fixed, so a pair of unequal grains has its own e and t_c.
  const LudingParams c = luding_from_restitution(1e4, 0.5, 0.4);
  const double m12 = reduced_mass(0.5, 1.5);
  const double tc = contact_time(c.kn, c.beta_n, m12);
  const auto [e_sim, tc_sim] = collide(c, 0.5, 1.5, tc / 200.0);
  EXPECT_NEAR(e_sim, restitution(c.kn, c.beta_n, m12), 0.01);
  EXPECT_NEAR(tc_sim, tc, 0.01 * tc);
}

TEST(ContactLaw, CoulombSticksBelowAndSaturatesAtMuFn) {
  LudingParams c = luding_from_restitution(1e4, 0.9, 0.4);
  const double overlap = 1e-3, r = 0.5, vt = 0.01, dt = 1e-4;
  const double fn = c.kn * overlap;  // no normal velocity
  double xi = 0.0;
  bool saturated = false;
  for (int k = 1; k <= 20000; ++k) {
    // j below i along y: n = +y, t = -x; relative velocity of i along t is vt.
    const ContactResult res =
        luding_contact(c, 0.0, 2 * r - overlap, 2 * r - overlap, r, r, -vt, 0.0, 0.0, 0.0, dt, xi);
    const double ft = -res.fx;  // f_t along t = -x
    const double f_stick = -c.kt * vt * dt * k - c.beta_t * vt;
    if (std::abs(f_stick) < c.mu_p * fn) {
      EXPECT_FALSE(res.sliding);
      EXPECT_NEAR(ft, f_stick, 1e-9 * fn);
    } else {
      EXPECT_TRUE(res.sliding);
      EXPECT_NEAR(std::abs(ft), c.mu_p * fn, 1e-12 * fn);
      // The spring is truncated: kt |xi| is at the Coulomb limit less the dashpot.
      EXPECT_NEAR(std::abs(c.kt * xi + c.beta_t * vt), c.mu_p * fn, 1e-9 * fn);
      saturated = true;
    }
    EXPECT_LE(std::abs(ft), c.mu_p * fn * (1 + 1e-12));
    EXPECT_NEAR(res.fy, fn, 1e-12 * fn);
  }
  EXPECT_TRUE(saturated);
}

TEST(ContactLaw, DissipatedPowerClosesThePairsLedger) {
  // Per evaluation: the power the pair's forces take from the grains' motion equals what the
  // normal spring and the tangential spring store plus what is dissipated, with the spring's
  // truncation while sliding counted as dissipation and its growth as storage. Over a whole
  // contact, closed by the release of the last spring energy (as when a pair opens), the
  // dissipation is non-negative.
  LudingParams c = luding_from_restitution(1e4, 0.5, 0.4);
  const double dt = 1e-4, ri = 0.5, rj = 0.5;
  double xi = 0.0, dissipated = 0.0;
  int sliding = 0;
  for (int k = 0; k < 1000; ++k) {
    const double a = 0.01 * k;
    const double dx = std::cos(a) * 0.999, dy = std::sin(a) * 0.999, dist = 0.999;
    const double dvx = std::sin(3 * a), dvy = std::cos(2 * a), wi = 0.3, wj = -0.7;
    const double xi_old = xi;
    const auto r = luding_contact(c, dx, dy, dist, ri, rj, dvx, dvy, wi, wj, dt, xi);
    const double nx = dx / dist, ny = dy / dist, overlap = ri + rj - dist;
    const double taken = -(r.fx * dvx + r.fy * dvy + r.torque_i * wi + r.torque_j * wj);
    const double normal_spring = -c.kn * overlap * (dvx * nx + dvy * ny);  // power it takes
    const double tangential_spring = 0.5 * c.kt * (xi * xi - xi_old * xi_old) / dt;
    EXPECT_NEAR(r.power_dissipated, taken - normal_spring - tangential_spring,
                1e-9 * (std::abs(taken) + std::abs(normal_spring) + 1.0));
    dissipated += r.power_dissipated * dt;
    sliding += r.sliding;
  }
  EXPECT_GT(sliding, 0);
  EXPECT_GE(dissipated + 0.5 * c.kt * xi * xi, 0.0);
}
