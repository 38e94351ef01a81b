// Sheared suspension with the fluid on (engine/fluid_coupling.hpp): a small cell of 200 grains,
// kn = 10^4, e = 0.9, mu_p = 0.4, at the contact-limited time step.
//   - the viscous point I/J = 0.1 (eta_f = 10, I = 10^-2) runs clean, with overlaps below 1 % of
//     d once the start-up transient is over, and the grains' energy ledger closes;
//   - the hard case eta_f = 10^3 (I/J = 10^-3) runs at a step 24 x beyond the explicit drag
//     limit with no NaN and overlaps below 1 % of d.
// The fluid profile uses the paper's averaging (200 steps per solve, 10^4 solves in memory).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "engine/contact_forces.hpp"
#include "engine/preparation.hpp"

namespace densus {
namespace {

const LudingParams kContacts = luding_from_restitution(1e4, 0.9, 0.4);

/// The jammed packing, prepared once (dry) and copied by each test.
const Scene& jammed_cell() {
  static const Scene cell = [] {
    CellParams cp;
    cp.n_grains = 200;
    cp.seed = 7;
    Scene s = make_shear_cell(cp);
    s.dt = contact_limited_dt(kContacts, cp.d_min, 1.0 / 50);
    StepPipeline dry;
    dry.add(std::make_unique<ContactForces>(kContacts));
    compress_to_jammed(s, dry, CompressParams{});
    return s;
  }();
  return cell;
}

/// The jammed cell sheared at gamma_dot in a fluid of viscosity eta (slabs of about d).
struct WetRun {
  Scene s;
  StepPipeline pipeline;
  WetRun(double eta, double shear_rate) : s(jammed_cell()) {
    pipeline.add(std::make_unique<ContactForces>(kContacts));
    start_shear(s, pipeline, shear_rate);
    FluidParams fluid;
    fluid.viscosity = eta;
    fluid.profile_every = 200;
    fluid.profile_memory = 10000;
    fluid.n_slabs = static_cast<int>(std::lround(s.walls.gap()));
    pipeline.fluid = make_fluid_coupling(fluid, DragParams{eta}, s);
    compute_forces(s, pipeline);
  }
  const ContactForces& contacts() const { return *pipeline.find<ContactForces>(); }
  bool finite() const {
    const Particles& p = s.particles;
    for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i)
      if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.vx[i]) ||
          !std::isfinite(p.vy[i]))
        return false;
    return std::isfinite(s.walls.top.y);
  }
  /// Energy stored in grains, contacts and the top wall's y-motion. The load's work is in
  /// injected_power (-P L_x v_y), so its potential P L_x y_top is not counted again here.
  double stored() const {
    const WallBody& top = s.walls.top;
    return kinetic_energy(s) + contact_elastic_energy(s, kContacts) +
           0.5 * top.mass * top.vy * top.vy;
  }
};

/// Time integrals of the ledger over a window (integrator.hpp, fluid_coupling.hpp).
struct Window {
  double injected = 0, contacts = 0, drag = 0, fluid = 0, fluid_walls = 0, to_grains = 0;
  double stored_change = 0, max_overlap = 0;
  bool finite = true;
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
    w.fluid_walls += f.wall_power(s) * s.dt;
    w.to_grains += f.to_grain_power() * s.dt;
    w.max_overlap = std::max(w.max_overlap, run.contacts().max_relative_overlap);
    if (k % 1000 == 0 && !run.finite()) {
      w.finite = false;
      return w;
    }
  }
  w.finite = run.finite();
  w.stored_change = run.stored() - e0;
  return w;
}

TEST(ViscousShear, ViscousPointRunsCleanAndTheGrainLedgerCloses) {
  const double eta = 10.0, rate = 1e-2;  // I/J = 0.1, I = 0.01, J = 0.1
  WetRun run(eta, rate);
  const long per_strain = std::lround(1.0 / (rate * run.s.dt));
  const Window start = run_window(run, per_strain / 2);  // start-up: jammed, not yet dilated
  ASSERT_TRUE(start.finite);
  const Window w = run_window(run, per_strain / 4);
  ASSERT_TRUE(w.finite);
  EXPECT_LT(w.max_overlap, 0.01);
  // The grains' ledger (exact per kick, O(dt^2) for the contacts): power from the walls through
  // contacts plus power from the fluid = contact and drag dissipation + change of stored energy.
  const double through_contacts = w.injected - w.fluid_walls;
  const double grains = through_contacts + w.to_grains - w.contacts - w.drag - w.stored_change;
  const double total = w.injected - w.contacts - w.drag - w.fluid - w.stored_change;
  const double fluid = w.fluid_walls - w.fluid - w.to_grains;
  std::printf("viscous point, %.2f strain: injected %.4g; dissipated: contacts %.3f, drag+A %.3f, "
              "fluid %.3f; stored change %.3g; max overlap %.4f\n",
              0.25, w.injected, w.contacts / w.injected, w.drag / w.injected,
              w.fluid / w.injected, w.stored_change, w.max_overlap);
  std::printf("  residuals / injected: grains %.2e, fluid %.2e, total %.2e (start-up max overlap "
              "%.4f)\n",
              grains / w.injected, fluid / w.injected, total / w.injected, start.max_overlap);
  EXPECT_GT(w.drag, 0.0);
  EXPECT_LT(std::abs(grains), 1e-2 * w.injected);
  // Not asserted: the fluid's own balance (walls -> fluid = Gamma_fluid + fluid -> grains) is
  // only as good as the convergence of the profile iteration, which with the paper's explicit
  // averaging is far from converged over this window (fluid_coupling.hpp, profile_gain()).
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
  std::printf("hard case, 20000 steps: max overlap %.4f, dissipated: contacts %.3f, drag+A "
              "%.3f, fluid %.3f of injected\n",
              w.max_overlap, w.contacts / w.injected, w.drag / w.injected, w.fluid / w.injected);
}

}  // namespace
}  // namespace densus
