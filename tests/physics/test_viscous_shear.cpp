// Sheared suspension with the fluid on (engine/fluid_coupling.hpp): a small cell of 200 grains,
// kn = 10^4, e = 0.9, mu_p = 0.4, at the contact-limited time step, with the default fluid
// profile (semi-implicit Newton solve every step, memory 1, slabs of d/3; fluid_profile.hpp).
//   - the viscous point I/J = 0.1 (eta_f = 10, I = 10^-2) and the inertial point I/J = 100
//     (eta_f = 10^-2, I = 10^-2) close the whole energy balance, walls -> contacts + drag +
//     fluid + stored, within 2 % (measured: 3e-4 and 3e-5; before the contacts counted their
//     springs' truncation and release, the inertial point missed by 0.5 %), and run
//     with overlaps below 1 % of d once the start-up transient is over;
//   - the hard case eta_f = 10^3 (I/J = 10^-3) runs at a step ~30 x beyond the explicit drag
//     limit with no NaN, overlaps below 1 % of d, and closes the balance too;
//   - the semi-implicit profile stays stable with the paper's 200 steps a solve and a memory of
//     only 10, where the paper's explicit scheme blows up (its gain here is ~10^3).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "tests/support/shear_cell.hpp"

namespace densus {
namespace {

/// The cell of every test here: 200 grains, seed 7, kn = 10^4, e = 0.9, mu_p = 0.4, dt = t_c/50
/// (tests/support/shear_cell.hpp), sheared at gamma_dot in a fluid of viscosity eta, with the
/// default profile unless told otherwise. The jammed packing is prepared once (dry) and copied.
struct WetRun : scenes::ShearCell {
  WetRun(double eta, double shear_rate, FluidParams fluid = FluidParams{}, bool films = false,
         double fluid_viscosity_factor = 1.0)
      : ShearCell(spec(eta, shear_rate, fluid, films, fluid_viscosity_factor), jammed_cell()) {}

  static scenes::ShearCellSpec spec(double eta, double shear_rate, const FluidParams& fluid,
                                    bool films, double fluid_viscosity_factor) {
    scenes::ShearCellSpec c;
    c.viscosity = eta;
    c.fluid_viscosity_factor = fluid_viscosity_factor;
    c.shear_rate = shear_rate;
    c.fluid = fluid;
    c.films = films;
    return c;
  }
  static const Scene& jammed_cell() {
    static const Scene cell = ShearCell::jammed(scenes::ShearCellSpec{});
    return cell;
  }
};

/// Time integrals of the ledger over a window (integrator.hpp, fluid_coupling.hpp).
struct Window {
  double injected = 0, contacts = 0, drag = 0, fluid = 0, fluid_walls = 0, to_grains = 0;
  double films = 0;  ///< Gamma_lubr (0 without lubrication)
  double stored_change = 0, max_overlap = 0, max_slip = 0;
  bool finite = true;
  /// The three balances, as fractions of the injected energy:
  /// grains: walls -> grains (through contacts) + fluid -> grains = contacts + drag + stored;
  /// fluid:  walls -> fluid = Gamma_fluid + fluid -> grains;
  /// total:  all walls = contacts + drag + Gamma_fluid + stored (their sum).
  double grains() const {
    return (injected - fluid_walls + to_grains - contacts - drag - films - stored_change) /
           injected;
  }
  double fluid_balance() const { return (fluid_walls - fluid - to_grains) / injected; }
  double total() const {
    return (injected - contacts - drag - films - fluid - stored_change) / injected;
  }
  void print(const char* name, double strain) const {
    std::printf("%s, %.3g strain: injected %.4g; dissipated: contacts %.3f, drag+A %.3f, fluid "
                "%.3f, films %.3f; stored change %.3g; max overlap %.4f\n",
                name, strain, injected, contacts / injected, drag / injected, fluid / injected,
                films / injected, stored_change, max_overlap);
    std::printf("  residuals / injected: grains %+.2e, fluid %+.2e, TOTAL %+.2e\n", grains(),
                fluid_balance(), total());
  }
};

Window run_window(WetRun& run, long steps) {
  Window w;
  const double e0 = run.stored();
  Scene& s = run.s;
  for (long k = 0; k < steps; ++k) {
    advance(s, run.pipeline);
    const FluidCoupling& f = *run.pipeline.fluid;
    w.injected += run.pipeline.injected_power * s.dt;
    w.contacts += run.pipeline.power[0] * s.dt;
    w.drag += run.pipeline.drag_power * s.dt;
    w.fluid += run.pipeline.fluid_power * s.dt;
    w.films += run.pipeline.lubrication_power * s.dt;
    w.fluid_walls += f.wall_power(s) * s.dt;
    w.to_grains += f.to_grain_power() * s.dt;
    w.max_overlap = std::max(w.max_overlap, run.contacts().max_relative_overlap);
    if (k % 1000 == 0) {
      if (!run.finite()) {
        w.finite = false;
        return w;
      }
      // |u_f| against the walls' speed: a diverging profile shows here first.
      const FluidProfile& p = f.profile();
      const double v = std::max(std::abs(s.walls.top.vx), std::abs(s.walls.bottom.vx));
      for (int j = 0; j <= p.n_slabs(); ++j)
        w.max_slip = std::max(w.max_slip, std::abs(p.velocity(p.node_y(j))) / v);
    }
  }
  w.finite = run.finite();
  w.stored_change = run.stored() - e0;
  return w;
}

/// Start-up (half a strain from the jammed packing), then a quarter strain measured.
Window steady_window(WetRun& run, double rate, const char* name, Window* start_up = nullptr) {
  const long per_strain = std::lround(1.0 / (rate * run.s.dt));
  const Window start = run_window(run, per_strain / 2);
  if (start_up) *start_up = start;
  if (!start.finite) return start;
  const Window w = run_window(run, per_strain / 4);
  w.print(name, 0.25);
  std::printf("  (start-up max overlap %.4f)\n", start.max_overlap);
  return w;
}

TEST(ViscousShear, ViscousPointClosesTheEnergyBalance) {
  const double eta = 10.0, rate = 1e-2;  // I/J = 0.1, I = 0.01, J = 0.1
  WetRun run(eta, rate);
  const Window w = steady_window(run, rate, "viscous point I/J = 0.1");
  ASSERT_TRUE(w.finite);
  EXPECT_LT(w.max_overlap, 0.01);
  EXPECT_GT(w.drag, 0.1 * w.injected);  // the fluid matters here
  EXPECT_GT(w.fluid, 0.1 * w.injected);
  EXPECT_LT(std::abs(w.grains()), 1e-2);         // exact per kick, O(dt^2) for the contacts
  EXPECT_LT(std::abs(w.fluid_balance()), 2e-3);  // measured ~1e-4: the one-step lag
  EXPECT_LT(std::abs(w.total()), 2e-2);          // issue 3: within 2 %
}

TEST(ViscousShear, ViscousPointWithAThickerProfileClosesTheEnergyBalance) {
  // The profile's viscosity 4 x the drag's (fluid_viscosity_factor, not the paper's model):
  // the fluid's stress and dissipation follow its own viscosity, the drag keeps eta_f, and
  // every balance must still close (fluid_coupling.hpp).
  const double eta = 10.0, rate = 1e-2, factor = 4.0;
  WetRun run(eta, rate, FluidParams{}, false, factor);
  EXPECT_DOUBLE_EQ(run.pipeline.fluid->profile().viscosity(), factor * eta);
  const Window w = steady_window(run, rate, "viscous point, profile 4 x thicker");
  ASSERT_TRUE(w.finite);
  EXPECT_LT(w.max_overlap, 0.01);
  // No-slip at both walls: int eta (du/dy)^2 dy >= eta (V_top - V_bottom)^2 / H (Cauchy-
  // Schwarz), the affine profile's, so Gamma_fluid must be at least 4 x the paper's bound.
  const FluidProfile& f = run.pipeline.fluid->profile();
  const double dv = run.s.walls.top.vx - run.s.walls.bottom.vx;
  const double window = 0.25 / rate;  // steady_window's measured quarter strain
  const double affine = factor * eta * dv * dv / f.gap() * run.s.box.lx * window;
  std::printf("  Gamma_fluid / affine bound: %.3f\n", w.fluid / affine);
  EXPECT_GT(w.fluid, 0.98 * affine);
  EXPECT_LT(std::abs(w.grains()), 1e-2);
  EXPECT_LT(std::abs(w.fluid_balance()), 2e-3);
  EXPECT_LT(std::abs(w.total()), 2e-2);
}

TEST(ViscousShear, InertialPointClosesTheEnergyBalance) {
  const double eta = 1e-2, rate = 1e-2;  // I/J = 100, I = 0.01, J = 10^-4
  WetRun run(eta, rate);
  const Window w = steady_window(run, rate, "inertial point I/J = 100");
  ASSERT_TRUE(w.finite);
  EXPECT_LT(w.max_overlap, 0.01);
  EXPECT_GT(w.drag, 0.0);
  EXPECT_GT(w.fluid, 0.0);
  EXPECT_LT(std::abs(w.grains()), 2e-2);  // measured 3e-5
  // The fluid carries little here; its own balance against what it carries:
  EXPECT_LT(std::abs(w.fluid_balance()) * w.injected,
            1e-2 * (std::abs(w.fluid_walls) + std::abs(w.to_grains) + w.fluid));
  EXPECT_LT(std::abs(w.total()), 2e-2);  // issue 3: within 2 %
}

TEST(ViscousShear, ViscousPointWithFilmsClosesTheEnergyBalance) {
  const double eta = 10.0, rate = 1e-2;  // I/J = 0.1
  WetRun run(eta, rate, FluidParams{}, true);
  const Window w = steady_window(run, rate, "viscous point with films, I/J = 0.1");
  ASSERT_TRUE(w.finite);
  EXPECT_GT(w.films, 0.01 * w.injected);  // the films matter here
  EXPECT_LT(std::abs(w.grains()), 2e-2);
  EXPECT_LT(std::abs(w.total()), 2e-2);  // issue 3: within 2 %
}

TEST(ViscousShear, InertialPointWithFilmsClosesTheEnergyBalance) {
  const double eta = 1e-2, rate = 1e-2;  // I/J = 100
  WetRun run(eta, rate, FluidParams{}, true);
  const Window w = steady_window(run, rate, "inertial point with films, I/J = 100");
  ASSERT_TRUE(w.finite);
  EXPECT_GT(w.films, 0.0);
  EXPECT_LT(std::abs(w.grains()), 2e-2);
  EXPECT_LT(std::abs(w.total()), 2e-2);  // issue 3: within 2 %
}

TEST(ViscousShear, HardCaseEta1000AtTheContactStep) {
  const double eta = 1000.0, rate = 1e-3;  // I/J = 10^-3, J = 1
  WetRun run(eta, rate);
  const Particles& p = run.s.particles;
  double smallest = 1e9;
  for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i)
    smallest = std::min(smallest, explicit_drag_dt_limit(
                                      run.pipeline.fluid->drag_coefficient_of(i), p.mass[i]));
  std::printf("hard case: dt = %.3g = %.1f x the explicit drag limit of the stiffest grain\n",
              run.s.dt, run.s.dt / smallest);
  EXPECT_GT(run.s.dt, 10.0 * smallest);
  const Window w = run_window(run, 20000);
  ASSERT_TRUE(w.finite);
  EXPECT_LT(w.max_overlap, 0.01);
  EXPECT_GT(w.drag, 0.0);
  w.print("hard case eta_f = 1000, 20000 steps", 20000 * rate * run.s.dt);
  EXPECT_LT(std::abs(w.total()), 2e-2);
}

TEST(ViscousShear, SemiImplicitProfileIsStableWithThePapersSamplingAndAShortMemory) {
  // 200 steps a solve, 10 in memory: the explicit scheme's ring would need a memory above its
  // gain ~10^3 here (profile_gain()). The semi-implicit solve stays bounded; its balance is
  // only transiently off, since the grains follow the fluid within 200 steps (fluid_profile.hpp).
  const double eta = 10.0, rate = 1e-2;
  FluidParams fluid;
  fluid.profile_every = 200;
  fluid.profile_memory = 10;
  WetRun run(eta, rate, fluid);
  std::printf("explicit gain of this cell: %.0f\n", run.pipeline.fluid->profile_gain());
  EXPECT_GT(run.pipeline.fluid->profile_gain(), 100.0);
  const long per_strain = std::lround(1.0 / (rate * run.s.dt));
  const Window start = run_window(run, per_strain / 4);
  ASSERT_TRUE(start.finite);
  const Window w = run_window(run, per_strain / 4);
  ASSERT_TRUE(w.finite);
  w.print("every 200, memory 10", 0.25);
  EXPECT_LT(w.max_overlap, 0.01);
  EXPECT_LT(std::max(start.max_slip, w.max_slip), 1.5);  // |u_f| stays within the walls' range
}

}  // namespace
}  // namespace densus
