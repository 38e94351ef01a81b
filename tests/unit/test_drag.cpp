// Unit tests of drag + Archimedes (PRL Eq. 1 and (iii)) and of the exact exponential kick: the
// relaxation rate at and far beyond the explicit limit, the steady velocity, the c -> 0 limit,
// and the energy ledger (dissipation = kinetic energy lost).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "engine/drag.hpp"
#include "engine/units.hpp"

namespace densus {
namespace {

// The stiffest case of the campaigns: smallest grain (d = 0.5), eta_f = 10^3, phi = 0.8.
constexpr double kMass = pi * 0.25 / 4.0;
constexpr double kEta = 1000.0;
constexpr double kPhi = 0.8;

double stiff_c() { return drag_coefficient(DragParams{kEta}, 0.5, kPhi); }

TEST(Drag, CoefficientFollowsThePaper) {
  const double eta = 3.0, phi = 0.6;
  DragParams p{eta};
  EXPECT_DOUBLE_EQ(drag_coefficient(p, 0.7, phi), 3 * pi * eta / (1 - phi));  // drag + Archimedes
  p.archimedes = false;
  EXPECT_DOUBLE_EQ(drag_coefficient(p, 0.7, phi), 3 * pi * eta);  // PRL Eq. (1), no size factor
  p.stokes_size_factor = true;
  EXPECT_DOUBLE_EQ(drag_coefficient(p, 0.7, phi), 3 * pi * eta * 0.7);  // Stokes, 3 pi eta d_i
  p.archimedes = true;
  EXPECT_DOUBLE_EQ(drag_coefficient(p, 0.7, phi), 3 * pi * eta * 0.7 / (1 - phi));
  // f_archi = phi/(1 - phi) f_drag, so c_total = c_drag (1 + phi/(1 - phi)).
  EXPECT_NEAR(drag_coefficient(p, 0.7, phi), 3 * pi * eta * 0.7 * (1 + phi / (1 - phi)), 1e-12);
  EXPECT_THROW(drag_coefficient(p, 0.7, 1.0), std::domain_error);
  EXPECT_THROW(drag_coefficient(p, 0.7, -0.1), std::domain_error);
  EXPECT_THROW(DragParams{-1.0}.validate(), std::invalid_argument);
  // A fixed phi in the factor replaces the local one, whatever the grain's height.
  p.stokes_size_factor = false;
  p.archimedes_phi = 0.65;
  EXPECT_DOUBLE_EQ(drag_coefficient(p, 0.7, phi), 3 * pi * eta / (1 - 0.65));
  EXPECT_DOUBLE_EQ(drag_coefficient(p, 0.7, 0.9), 3 * pi * eta / (1 - 0.65));
  p.archimedes_phi = 1.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_DOUBLE_EQ(explicit_drag_dt_limit(4.0, 2.0), 1.0);
  EXPECT_TRUE(std::isinf(explicit_drag_dt_limit(0.0, 2.0)));
}

TEST(Drag, ExplicitUpdateIsUnstableBeyondItsLimit) {
  // Why the exact kick exists: explicit v += c (u - v) dt/m diverges for c dt/m > 2.
  const double c = stiff_c(), dt = 1.25 * explicit_drag_dt_limit(c, kMass);
  double v_explicit = 1.0, v_exact = 1.0;
  for (int n = 0; n < 100; ++n) {
    v_explicit += c * (0.0 - v_explicit) * dt / kMass;
    exponential_kick(c, kMass, 0.0, 0.0, dt, v_exact);
  }
  EXPECT_GT(std::abs(v_explicit), 1e6);
  EXPECT_LT(std::abs(v_exact), 1e-100);
}

TEST(Drag, FreeGrainRelaxesAtTheExactRateAtAnyStep) {
  const double c = stiff_c(), u = 0.37, v0 = -1.2;
  const double limit = explicit_drag_dt_limit(c, kMass);
  for (double factor : {0.01, 0.1, 1.0, 10.0, 100.0}) {
    const double dt = factor * limit;
    double v = v0;
    for (int n = 1; n <= 400; ++n) {
      exponential_kick(c, kMass, u, 0.0, dt, v);
      const double exact = u + (v0 - u) * std::exp(-c * n * dt / kMass);
      ASSERT_TRUE(std::isfinite(v));
      ASSERT_NEAR(v, exact, 1e-13 * std::abs(v0 - u)) << "dt = " << factor << " x limit, n " << n;
    }
  }
}

TEST(Drag, SteadyVelocityIsUPlusForceOverC) {
  const double c = stiff_c(), u = 0.37, f = 2.5, v0 = -1.2;
  const double v_inf = u + f / c;
  for (double factor : {0.1, 1.0, 100.0}) {
    const double dt = factor * explicit_drag_dt_limit(c, kMass);
    double v = v0;
    for (int n = 1; n <= 300; ++n) {
      exponential_kick(c, kMass, u, f, dt, v);
      const double exact = v_inf + (v0 - v_inf) * std::exp(-c * n * dt / kMass);
      ASSERT_NEAR(v, exact, 1e-13 * std::abs(v0 - v_inf));
    }
    EXPECT_NEAR(v, v_inf, 1e-15);
  }
}

TEST(Drag, WithoutDragItIsThePlainKick) {
  const double m = 0.8, u = 0.3, f = 1.7, h = 0.01, v0 = -0.4;
  double v = v0;
  exponential_kick(0.0, m, u, f, h, v);
  EXPECT_EQ(v, v0 + f * h / m);
  DragKick k = exponential_kick_ledger(0.0, m, u, f, h, v = v0);
  EXPECT_EQ(v, v0 + f * h / m);
  EXPECT_EQ(k.impulse, 0.0);
  EXPECT_EQ(k.dissipated, 0.0);
  EXPECT_NEAR(k.displacement, v0 * h + 0.5 * f * h * h / m, 1e-18);
  // Tiny c: the explicit kick to first order in c h/m, with no cancellation.
  for (double c : {1e-300, 1e-12, 1e-8, 1e-5}) {
    exponential_kick(c, m, u, f, h, v = v0);
    const double x = c * h / m;
    const double first_order = v0 + (f + c * (u - v0)) * h / m * (1 - 0.5 * x);
    EXPECT_NEAR(v, first_order, 1e-16 + 1e-15 * x) << "c = " << c;
  }
}

TEST(Drag, KickVariantsAgreeBitForBit) {
  for (double c : {0.0, 1e-6, 0.3, 30.0, 3e4}) {
    const double m = 0.6, u = 0.25, f = -0.8, h = 1e-3, v0 = 0.9;
    double a = v0, b = v0, s = v0;
    exponential_kick(c, m, u, f, h, a);
    exponential_kick_ledger(c, m, u, f, h, b);
    exponential_kick_scaled(c, h / m * relaxation_factor(c * h / m), u, f, s);
    EXPECT_EQ(a, b);
    EXPECT_EQ(a, s);
  }
}

TEST(Drag, RelaxationFactorIsAccurate) {
  for (double x : {0.0, 1e-12, 1e-6, 9.99e-6, 1.001e-5, 1e-3, 0.3, 1.0, 7.0, 80.0, 1e6}) {
    const long double xl = x;
    const long double exact = x == 0 ? 1.0L : -std::expm1(-xl) / xl;
    EXPECT_NEAR(relaxation_factor(x), static_cast<double>(exact), 2e-16 * exact) << "x = " << x;
  }
}

/// Reference ledger by 5-point Gauss-Legendre quadrature (400 panels, long double) of the exact
/// slip delta(t) = delta0 e^{-kt} + a t psi1(kt), a = -f/m, k = c/m.
DragKick quadrature_ledger(double c, double m, double u, double f, double h, double v0) {
  const long double k = static_cast<long double>(c) / m, a = -static_cast<long double>(f) / m;
  const long double d0 = static_cast<long double>(u) - v0;
  auto slip = [&](long double t) {
    const long double kt = k * t;
    const long double psi = kt == 0 ? 1.0L : -std::expm1(-kt) / kt;
    return d0 * std::exp(-kt) + a * t * psi;
  };
  const long double nodes[5] = {0.0L, -0.538469310105683091036L, 0.538469310105683091036L,
                                -0.906179845938663992798L, 0.906179845938663992798L};
  const long double weights[5] = {0.568888888888888888889L, 0.478628670499366468041L,
                                  0.478628670499366468041L, 0.236926885056189087514L,
                                  0.236926885056189087514L};
  constexpr int kPanels = 400;
  const long double w = static_cast<long double>(h) / kPanels;
  long double s1 = 0, s2 = 0;
  for (int p = 0; p < kPanels; ++p)
    for (int q = 0; q < 5; ++q) {
      const long double d = slip(w * (p + 0.5L + 0.5L * nodes[q]));
      s1 += 0.5L * w * weights[q] * d;
      s2 += 0.5L * w * weights[q] * d * d;
    }
  return {static_cast<double>(c * s1), static_cast<double>(c * s2),
          static_cast<double>(u * static_cast<long double>(h) - s1)};
}

TEST(Drag, LedgerMatchesQuadratureOnBothSidesOfTheSeriesSwitch) {
  const double m = 0.5, u = 0.4, f = -1.3, v0 = -0.7, h = 0.01;
  for (double x : {1e-9, 1e-4, 0.05, 0.49, 0.5, 0.51, 2.0, 40.0}) {
    const double c = x * m / h;
    double v = v0;
    const DragKick k = exponential_kick_ledger(c, m, u, f, h, v);
    const DragKick ref = quadrature_ledger(c, m, u, f, h, v0);
    EXPECT_NEAR(k.impulse, ref.impulse, 1e-13 * std::abs(ref.impulse)) << "x = " << x;
    EXPECT_NEAR(k.dissipated, ref.dissipated, 1e-13 * ref.dissipated) << "x = " << x;
    EXPECT_NEAR(k.displacement, ref.displacement, 1e-13 * std::abs(ref.displacement));
    EXPECT_NEAR(m * (v - v0), f * h + k.impulse, 1e-15);  // momentum: m dv = F h + J
  }
}

TEST(Drag, LedgerClosesTheKineticEnergyExactly) {
  // Delta(m v^2/2) = F X + u J - D along the exact trajectory, for any c h/m.
  const double m = 0.3, h = 2e-3;
  for (double x : {1e-7, 0.01, 0.3, 0.7, 5.0, 200.0})
    for (double f : {0.0, 0.9, -40.0})
      for (double u : {0.0, 0.5}) {
        const double c = x * m / h, v0 = -0.35;
        double v = v0;
        const DragKick k = exponential_kick_ledger(c, m, u, f, h, v);
        const double dk = 0.5 * m * (v - v0) * (v + v0);
        // The stored v itself carries a rounding of eps |v|, hence the last term.
        const double tol =
            1e-13 * (std::abs(f * k.displacement) + std::abs(u * k.impulse) + k.dissipated) +
            1e-15 * m * v0 * v0;
        EXPECT_NEAR(dk, f * k.displacement + u * k.impulse - k.dissipated, tol)
            << "x " << x << " f " << f << " u " << u;
        EXPECT_GE(k.dissipated, 0.0);
      }
}

TEST(Drag, DissipationOverARelaxationEqualsTheKineticEnergyLost) {
  // F_other = 0: summed D equals the kinetic energy lost (in the fluid's frame when u != 0),
  // at the explicit limit, 100x beyond it, and at a step 100x below it.
  const double c = stiff_c();
  for (double u : {0.0, 0.6})
    for (double factor : {0.01, 1.0, 100.0}) {
      const double dt = factor * explicit_drag_dt_limit(c, kMass), v0 = 1.4;
      double v = v0, dissipated = 0.0;
      for (int n = 0; n < 5000; ++n)
        dissipated += exponential_kick_ledger(c, kMass, u, 0.0, dt, v).dissipated;
      const double lost = 0.5 * kMass * ((v0 - u) * (v0 - u) - (v - u) * (v - u));
      EXPECT_NEAR(dissipated, lost, 1e-10 * lost) << "u " << u << " dt " << factor << " x limit";
      EXPECT_NEAR(v, u, 1e-12);
    }
}

}  // namespace
}  // namespace densus
