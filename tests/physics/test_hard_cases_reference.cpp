// Hard cases against a smaller-dt reference (issue 9). Each case starts two identical jammed
// cells of 200 grains (tests/support/shear_cell.hpp), shears one at the run's time step and
// the other at half of it over the same time, and asserts:
//   - no NaN or Inf, and overlaps below the stated bound;
//   - the energy ledger balances: walls = contacts + drag + films + fluid + stored change,
//     within 2 % of the injected energy;
//   - the run agrees with its dt/2 reference: the wall friction tau/P over the window within
//     2 % and the final gap within 10^-3 d. From the same state over a window this short the
//     two trajectories differ by the scheme's error only (second order), not yet by chaos.
//     Dense and collisional flows at I >= 0.05 decorrelate within ~10^4 steps: their window
//     is 2000 steps (kn = 10^5 keeps 20000, with its gap held to 10^-2 d).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "tests/support/shear_cell.hpp"

using namespace densus;
using scenes::LedgerWindow;
using scenes::ShearCell;
using scenes::ShearCellSpec;

namespace {
struct HardCase {
  std::string name;
  ShearCellSpec spec;
  long steps;          ///< window at the run's dt (the reference takes twice as many)
  double max_overlap;  ///< bound on the largest overlap / smaller diameter
  double gap_tolerance = 1e-3;  ///< [d]
};

void check(const HardCase& hc) {
  ShearCell run(hc.spec), ref(hc.spec);
  ref.s.dt *= 0.5;
  const LedgerWindow w = scenes::run_ledger(run, hc.steps);
  const LedgerWindow r = scenes::run_ledger(ref, 2 * hc.steps);
  ASSERT_TRUE(w.finite) << hc.name;
  ASSERT_TRUE(r.finite) << hc.name;
  const double gap_diff = run.s.walls.gap() - ref.s.walls.gap();
  std::printf("%s: dt = %.3g, %ld steps; ledger residual %+.2e (dt/2: %+.2e); wall mu %.4f vs "
              "%.4f at dt/2; gap difference %+.2e; max overlap %.2e\n",
              hc.name.c_str(), run.s.dt, hc.steps, w.residual(), r.residual(), w.wall_mu(),
              r.wall_mu(), gap_diff, w.max_overlap);
  EXPECT_LT(w.max_overlap, hc.max_overlap) << hc.name;
  EXPECT_LT(std::abs(w.residual()), 2e-2) << hc.name;
  EXPECT_LT(std::abs(r.residual()), 2e-2) << hc.name;
  EXPECT_NEAR(w.wall_mu() / r.wall_mu(), 1.0, 2e-2) << hc.name;
  EXPECT_LT(std::abs(gap_diff), hc.gap_tolerance) << hc.name;
}

ShearCellSpec wet(double viscosity, double shear_rate) {
  ShearCellSpec s;
  s.viscosity = viscosity;
  s.shear_rate = shear_rate;
  return s;
}
}  // namespace

TEST(HardCasesReference, VeryViscousFluidIOverJ1e2) {
  check({"I/J = 1e-2 (eta_f = 100), J = 0.1", wet(100.0, 1e-3), 20000, 0.01});
}

TEST(HardCasesReference, VeryViscousFluidIOverJ1e3) {
  check({"I/J = 1e-3 (eta_f = 1000), J = 0.1", wet(1000.0, 1e-4), 20000, 0.01});
}

TEST(HardCasesReference, LubricationFilmsClosingWithDelta1e3) {
  ShearCellSpec s = wet(10.0, 1e-2);
  s.films = true;
  s.film_delta = 1e-3;  // coefficient 3 pi eta d / (8 delta) ~ 10^4 eta at contact
  check({"films, delta = 1e-3, I/J = 0.1", s, 20000, 0.02});
}

TEST(HardCasesReference, NearJammingDry) {
  ShearCellSpec s;
  s.shear_rate = 3.162e-4;  // the paper tier's lowest I
  check({"near jamming, dry, I = 10^-3.5", s, 20000, 0.01});
}

TEST(HardCasesReference, StiffContactsKn1e5) {
  ShearCellSpec s;
  s.kn = 1e5;
  s.shear_rate = 0.1;
  check({"kn = 1e5, I = 0.1", s, 20000, 0.005, 1e-2});
}

TEST(HardCasesReference, FrictionlessGasLikeFlow) {
  ShearCellSpec s;
  s.mu_p = 0.0;
  s.restitution = 0.1;
  s.shear_rate = 0.5;
  check({"mu_p = 0, e = 0.1, I = 0.5", s, 2000, 0.05});
}

TEST(HardCasesReference, WallGrainOverlappingABulkGrainAtTheStart) {
  ShearCellSpec s;
  s.shear_rate = 0.05;
  s.before_compress = [](Scene& scene) {  // a bulk grain 30 % of a diameter into a wall grain
    Particles& p = scene.particles;
    const std::uint32_t w = scene.walls.bottom.grains[3];
    const std::size_t b = p.bulk_begin;
    p.x[b] = p.x[w];
    p.y[b] = p.y[w] + p.radius[w] + p.radius[b] - 0.6 * std::min(p.radius[w], p.radius[b]);
  };
  check({"wall grain overlapping a bulk grain, I = 0.05", s, 2000, 0.01});
}

TEST(HardCasesReference, SuddenTenfoldPressureJump) {
  ShearCellSpec s;
  s.shear_rate = 0.05;
  s.pressure_after_start = 10.0;  // the load jumps as the shear starts
  check({"pressure jump to 10 P, I = 0.05", s, 2000, 0.02});
}
