// Unit tests of the fluid coupled to the step (engine/fluid_coupling.hpp): exact relaxation far
// beyond the explicit drag limit, the ledger against the tested kernel, momentum given to the
// grains = momentum taken from the fluid, no added stability limit on a contact, the local
// volume fraction, and the dry path left alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "engine/preparation.hpp"
#include "engine/rng.hpp"
#include "engine/units.hpp"
#include "tests/support/free_grains.hpp"

namespace densus {
namespace {

/// Free grains between two walls without grains at y = 0 and y = 10 (no-slip planes of the
/// fluid only), moving at -+ gamma_dot H/2 along x.
Scene walled_box(double lx, double shear_rate) {
  Scene s = scenes::free_grains(lx);
  s.walls.bottom.y = 0.0;
  s.walls.top.y = 10.0;  // mass 0: the top wall does not move along y
  s.walls.shear_rate = shear_rate;
  s.walls.impose_shear_velocity();
  return s;
}

FluidParams fluid_params(double eta, int every, int memory, int n_slabs,
                         ProfileScheme scheme = ProfileScheme::semi_implicit) {
  FluidParams f;
  f.viscosity = eta;
  f.scheme = scheme;
  f.profile_every = every;
  f.profile_memory = memory;
  f.n_slabs = n_slabs;
  return f;
}

constexpr int kNever = 1 << 30;  // profile_every that never solves: the fluid stays Couette


TEST(CoupledStep, FreeGrainRelaxesAtTheDragRateFarBeyondTheExplicitLimit) {
  const double eta = 1000.0, u_wall = 0.5;
  for (double factor : {0.01, 1.0, 100.0}) {
    Scene s = walled_box(50.0, 2.0 * u_wall / 10.0);
    s.particles.add(25.0, 7.5, 1.0, Kind::bulk);  // u_f(7.5) = 0.25 in the Couette fluid
    const double vx0 = -1.0;
    s.particles.vx[0] = vx0;
    StepPipeline pipeline;
    s.dt = 1.0;  // placeholder until c is known
    scenes::finish(s, pipeline);
    pipeline.fluid =
        make_fluid_coupling(fluid_params(eta, kNever, 1, 10), DragParams{eta}, s);
    ASSERT_TRUE(pipeline.fluid);
    // One grain of area pi/4 filling the slab [7, 8] of area L_x x 1 up to phi.
    const double phi = pi / 4.0 / 50.0;
    EXPECT_NEAR(pipeline.fluid->volume_fraction()[7], phi, 1e-14);
    EXPECT_EQ(pipeline.fluid->volume_fraction()[6], 0.0);
    const double c = pipeline.fluid->drag_coefficient_of(0);
    EXPECT_NEAR(c, drag_coefficient(DragParams{eta}, 1.0, phi), 1e-12 * c);
    const double m = s.particles.mass[0], u = pipeline.fluid->profile().velocity(7.5);
    EXPECT_NEAR(u, 0.25, 1e-15);
    s.dt = factor * explicit_drag_dt_limit(c, m);
    const double ke0 = kinetic_energy(s);
    double work_minus_loss = 0.0, impulse = 0.0, loss = 0.0;
    for (int n = 1; n <= 300; ++n) {
      advance(s, pipeline);
      const double exact = u + (vx0 - u) * std::exp(-c * n * s.dt / m);
      ASSERT_TRUE(std::isfinite(s.particles.vx[0]));
      ASSERT_NEAR(s.particles.vx[0], exact, 1e-13) << factor << " x limit, step " << n;
      ASSERT_EQ(s.particles.vy[0], 0.0);
      work_minus_loss += (pipeline.fluid->to_grain_power() - pipeline.drag_power) * s.dt;
      impulse += pipeline.fluid->step_impulse_x();
      loss += pipeline.drag_power * s.dt;
    }
    // Grain ledger: Delta(m v^2/2) = u J - D, and J = m Delta v, both to round-off.
    EXPECT_NEAR(kinetic_energy(s) - ke0, work_minus_loss, 1e-12 * ke0);
    EXPECT_NEAR(impulse, m * (s.particles.vx[0] - vx0), 1e-12 * m);
    EXPECT_GT(loss, 0.0);
  }
}

/// A few overlapping grains with random motion in a sheared Couette fluid.
Scene cluster(std::uint64_t seed, StepPipeline& pipeline, const LudingParams& c) {
  Scene s = walled_box(30.0, 0.2);
  Rng rng(seed);
  scenes::add_random_grains(s, rng, 40, 10, 16, 2, 8);
  s.dt = contact_limited_dt(c, 0.5, 1.0 / 50);
  pipeline = scenes::contacts_only(c);
  scenes::finish(s, pipeline);
  return s;
}

TEST(CoupledStep, LedgerAndVelocitiesMatchTheKernel) {
  // Replays one step's two recorded kicks with exponential_kick_ledger and compares.
  const LudingParams c = luding_from_restitution(1e4, 0.5, 0.4);
  for (double eta : {0.01, 5.0, 1000.0}) {
    StepPipeline pipeline;
    Scene s = cluster(3, pipeline, c);
    pipeline.fluid = make_fluid_coupling(fluid_params(eta, kNever, 1, 10), DragParams{eta}, s);
    const FluidCoupling& fluid = *pipeline.fluid;
    for (int step = 0; step < 20; ++step) {
      const Particles before = s.particles;
      const Forces f_old = s.forces;
      const double h = 0.5 * s.dt;
      advance(s, pipeline);
      // The gap and the wall velocities are fixed, so u_f is the same function at t and t+dt.
      double d_sum = 0.0, j_sum = 0.0, work = 0.0;
      for (std::size_t i = 0; i < before.size(); ++i) {
        const double ci = fluid.drag_coefficient_of(i), m = before.mass[i];
        double vx = before.vx[i], vy = before.vy[i];
        const double u0 = fluid.profile().velocity(before.y[i]);
        const DragKick x1 = exponential_kick_ledger(ci, m, u0, f_old.fx[i], h, vx);
        const DragKick y1 = exponential_kick_ledger(ci, m, 0.0, f_old.fy[i], h, vy);
        const double u1 = fluid.profile().velocity(s.particles.y[i]);
        const DragKick x2 = exponential_kick_ledger(ci, m, u1, s.forces.fx[i], h, vx);
        const DragKick y2 = exponential_kick_ledger(ci, m, 0.0, s.forces.fy[i], h, vy);
        EXPECT_NEAR(s.particles.vx[i], vx, 1e-14);
        EXPECT_NEAR(s.particles.vy[i], vy, 1e-14);
        d_sum += x1.dissipated + y1.dissipated + x2.dissipated + y2.dissipated;
        j_sum += x1.impulse + x2.impulse;
        work += u0 * x1.impulse + u1 * x2.impulse;
      }
      ASSERT_GT(d_sum, 0.0);
      EXPECT_NEAR(pipeline.drag_power * s.dt, d_sum, 1e-12 * d_sum) << "eta " << eta;
      EXPECT_NEAR(fluid.step_impulse_x(), j_sum, 1e-12 * std::abs(d_sum / s.dt) * s.dt + 1e-14);
      EXPECT_NEAR(fluid.to_grain_power() * s.dt, work, 1e-12 * d_sum + 1e-15);
    }
  }
}

TEST(CoupledStep, MomentumGivenToTheGrainsIsTakenFromTheFluid) {
  // A loose sheared cell: contacts, walls and drag. Over one solve of the profile the drag
  // impulse the grains received, measured from their momentum and the other forces, must equal
  // the ledger's, and the fluid's walls must supply, L_x dt every (tau_top - tau_bottom), the
  // loads the solve used: with explicit_paper the ledger itself; with semi_implicit the ledger
  // plus the linearised response dt sum_kicks (c_i/2) (u_new(y_i) - u_seen_i), replayed here
  // kick by kick (fluid_profile.hpp).
  for (ProfileScheme scheme : {ProfileScheme::explicit_paper, ProfileScheme::semi_implicit}) {
    CellParams cp;
    cp.n_grains = 120;
    cp.seed = 4;
    Scene s = make_shear_cell(cp);
    const LudingParams c = luding_from_restitution(1e4, 0.9, 0.4);
    s.dt = contact_limited_dt(c, cp.d_min, 1.0 / 50);
    StepPipeline pipeline = scenes::contacts_only(c);
    s.neighbours.build(s.particles, s.box);
    start_shear(s, pipeline, 0.05);
    for (double eta : {0.1, 10.0, 1000.0}) {
      const int every = 50;
      pipeline.fluid =
          make_fluid_coupling(fluid_params(eta, every, 1, 12, scheme), DragParams{eta}, s);
      const FluidCoupling& fluid = *pipeline.fluid;
      const Particles& p = s.particles;
      auto momentum = [&] {
        double px = 0.0;
        for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) px += p.mass[i] * p.vx[i];
        return px;
      };
      auto bulk_fx = [&] {
        double fx = 0.0;
        for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) fx += s.forces.fx[i];
        return fx;
      };
      // One solve first, so that the measured window runs in a profile that is not Couette.
      for (int step = 0; step < every; ++step) advance(s, pipeline);
      const double p0 = momentum();
      auto bulk_abs = [&] {  // the size of the terms, for the round-off of the sums
        double a = 0.0;
        for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i)
          a += p.mass[i] * std::abs(p.vx[i]) + s.dt * std::abs(s.forces.fx[i]);
        return a;
      };
      // Every recorded kick: grain, reduced height s = (y - y_b)/H and the u_f it felt.
      struct Kick {
        std::size_t i;
        double s, u;
      };
      std::vector<Kick> kicks;
      auto record = [&](const FluidProfile& f) {
        for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i)
          kicks.push_back({i, (p.y[i] - f.node_y(0)) / f.gap(), f.velocity(p.y[i])});
      };
      double other = 0.0, ledger = 0.0, scale = 0.0;
      for (int step = 0; step < every; ++step) {
        const double f_old = bulk_fx();
        FluidProfile in_use = fluid.profile();  // the profile of this step's kicks
        record(in_use);                          // first half kick: start-of-step heights
        advance(s, pipeline);
        const Walls& w = s.walls;  // second half kick: the walls and heights after the drift
        in_use.set_walls(w.bottom.y, w.top.y, w.bottom.vx, w.top.vx);
        record(in_use);
        other += 0.5 * s.dt * (f_old + bulk_fx());
        ledger += fluid.step_impulse_x();
        scale += std::abs(fluid.step_impulse_x());
      }
      const double round_off = 1e-13 * (bulk_abs() * every + scale);
      ASSERT_EQ(fluid.profile().solves(), 2);
      const double received = momentum() - p0 - other;
      const FluidProfile& f = fluid.profile();
      const double supplied =
          s.box.lx * s.dt * every * (f.wall_shear_stress_top() - f.wall_shear_stress_bottom());
      // The loads are small differences of the large terms c_i u (B and C u in the solve): the
      // round-off scale is their size.
      double response = 0.0, response_scale = 0.0;
      if (scheme == ProfileScheme::semi_implicit) {
        for (const Kick& k : kicks) {
          const double u_new = f.velocity(f.node_y(0) + k.s * f.gap());
          const double half_c_dt = 0.5 * fluid.drag_coefficient_of(k.i) * s.dt;
          response += half_c_dt * (u_new - k.u);
          response_scale += half_c_dt * (std::abs(u_new) + std::abs(k.u));
        }
      }
      ASSERT_GT(scale, 0.0);
      EXPECT_NEAR(received, ledger, round_off) << "eta " << eta;
      EXPECT_NEAR(supplied, ledger + response, 1e-12 * (scale + response_scale))
          << "eta " << eta;
      EXPECT_GT(scale, 1e3 * round_off) << "eta " << eta;  // the drag impulse is not round-off
      if (scheme == ProfileScheme::semi_implicit)
        std::printf("eta %g: over one solve, deposits %.3e, linearised response %.3e\n", eta,
                    ledger, response);
    }
  }
}

TEST(CoupledStep, DepositsOfGrainsThatChangeSlabReachTheFluid) {
  // Free grains crossing the slabs (|v_y| up to 1, slabs 10/12 high, 2 time units a solve):
  // each grain's sums go into the profile when it changes slab (FluidCoupling, "Deposits in
  // each grain's own sums"), and the solve's loads must still be every kick's. The walls then
  // supply, L_x dt every (tau_top - tau_bottom), the ledger's impulse plus the linearised
  // response sum_kicks dt (c_i/2) (u_new(y_i) - u_seen_i), replayed kick by kick, as in
  // MomentumGivenToTheGrainsIsTakenFromTheFluid (whose window sees no grain change slab).
  const double eta = 0.01;  // drag time m/c ~ 10: the grains keep their vertical motion
  const int every = 200, n_slabs = 12;
  Scene s = walled_box(30.0, 0.2);
  Rng rng(7);
  scenes::add_random_grains(s, rng, 40, 0, 30, 2.5, 7.5);
  StepPipeline pipeline;  // no contacts: the drag alone
  scenes::finish(s, pipeline);
  s.dt = 0.01;
  pipeline.fluid = make_fluid_coupling(fluid_params(eta, every, 1, n_slabs), DragParams{eta}, s);
  const FluidCoupling& fluid = *pipeline.fluid;
  const Particles& p = s.particles;
  for (int step = 0; step < every; ++step) advance(s, pipeline);  // a profile that is not Couette
  struct Kick {
    std::size_t i;
    double y, u, c;
  };
  std::vector<Kick> kicks;  // every recorded kick: grain, height, the u_f it felt, its c_i
  double ledger = 0.0, scale = 0.0;
  for (int step = 0; step < every; ++step) {
    // The profile and the c_i of this step's kicks (both change at the last step's end).
    const FluidProfile in_use = fluid.profile();
    std::vector<double> c(p.size());
    for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) c[i] = fluid.drag_coefficient_of(i);
    auto record = [&] {
      for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i)
        kicks.push_back({i, p.y[i], in_use.velocity(p.y[i]), c[i]});
    };
    record();  // the opening kick: start-of-step heights
    advance(s, pipeline);
    record();  // the closing kick: after the drift (the walls do not move)
    ledger += fluid.step_impulse_x();
    scale += std::abs(fluid.step_impulse_x());
  }
  const FluidProfile& f = fluid.profile();
  ASSERT_EQ(f.solves(), 2);
  int slab_changes = 0;
  const std::size_t nb = p.bulk_end - p.bulk_begin;
  for (std::size_t k = nb; k < kicks.size(); ++k)
    slab_changes += f.slab_of(kicks[k].y) != f.slab_of(kicks[k - nb].y);
  EXPECT_GT(slab_changes, 20);  // of 40 grains
  double response = 0.0, response_scale = 0.0;
  for (const Kick& k : kicks) {
    const double u_new = f.velocity(k.y), half_c_dt = 0.5 * k.c * s.dt;
    response += half_c_dt * (u_new - k.u);
    response_scale += half_c_dt * (std::abs(u_new) + std::abs(k.u));
  }
  const double supplied =
      s.box.lx * s.dt * every * (f.wall_shear_stress_top() - f.wall_shear_stress_bottom());
  ASSERT_GT(scale, 0.0);
  EXPECT_NEAR(supplied, ledger + response, 1e-12 * (scale + response_scale));
  EXPECT_GT(std::abs(ledger), 1e-3 * (scale + response_scale));  // not round-off
  std::printf("over one solve: %d slab changes, deposits %.3e, linearised response %.3e\n",
              slab_changes, ledger, response);
}

TEST(CoupledStep, DragAddsNoStabilityLimitToAContact) {
  // Two overlapping grains, elastic frictionless contact, fluid at rest. Dry, the step is
  // stable for omega_0 dt < 2; with drag the bound is 2 sqrt(x coth x) >= 2 (integrator.hpp).
  // Here omega_0 dt = 1.8 for the pair, at every viscosity up to far beyond the explicit limit.
  // No blow-up: the energy stays below Verlet's dry bound 1/(1 - (omega_0 dt/2)^2) = 5.3 times
  // the initial, and the contact opens (overdamped, it creeps open: overlap 0.05 -> < 0.01).
  const LudingParams c = scenes::elastic(1e4);
  for (double eta : {0.0, 0.1, 1.0, 10.0, 100.0, 1e3, 1e4}) {
    Scene s = walled_box(30.0, 0.0);
    s.particles.add(15.0, 5.0, 0.5, Kind::bulk);
    s.particles.add(15.45, 5.0, 0.5, Kind::bulk);  // 10 % overlap
    StepPipeline pipeline = scenes::contacts_only(c);
    const double omega0 = std::sqrt(c.kn / reduced_mass(0.5, 0.5));
    s.dt = 1.8 / omega0;
    scenes::finish(s, pipeline);
    pipeline.fluid = make_fluid_coupling(fluid_params(eta, kNever, 1, 10), DragParams{eta}, s);
    if (eta >= 100.0) {
      const double limit = explicit_drag_dt_limit(pipeline.fluid->drag_coefficient_of(0),
                                                  s.particles.mass[0]);
      EXPECT_GT(s.dt, limit) << "eta " << eta;
    }
    const double e0 = contact_elastic_energy(s, c);
    double worst = 0.0;
    for (int k = 0; k < 2000; ++k) {
      advance(s, pipeline);
      const double e = kinetic_energy(s) + contact_elastic_energy(s, c);
      ASSERT_TRUE(std::isfinite(e)) << "eta " << eta;
      worst = std::max(worst, e);
    }
    EXPECT_LT(worst, 5.3 * e0) << "eta " << eta;
    EXPECT_GT(s.particles.x[1] - s.particles.x[0], 0.49) << "eta " << eta;
  }
}

/// Area of the disk (centre height yc, radius r) below height t, from the circular segment.
double area_below(double t, double yc, double r) {
  if (t <= yc - r) return 0.0;
  if (t >= yc + r) return pi * r * r;
  const double a = std::acos((yc - t) / r);  // half-angle of the segment below t
  return r * r * (a - std::sin(a) * std::cos(a));
}

TEST(CoupledStep, VolumeFractionIsTheExactAreaOfTheGrains) {
  // Slabs of height >= d: phi_j is the area of every grain (bulk and wall) inside slab j over
  // its area, so the slab sums add up to the solid area inside the gap.
  CellParams cp;
  cp.n_grains = 120;
  cp.seed = 2;
  const Scene s = make_shear_cell(cp);
  const int n = static_cast<int>(std::floor(s.walls.gap()));
  FluidCoupling fluid(fluid_params(1.0, kNever, 1, n), DragParams{1.0}, s);
  const FluidProfile& f = fluid.profile();
  const Particles& p = s.particles;
  double inside = 0.0, in_slab_3 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    inside += area_below(f.node_y(n), p.y[i], p.radius[i]) -
              area_below(f.node_y(0), p.y[i], p.radius[i]);
    in_slab_3 += area_below(f.node_y(4), p.y[i], p.radius[i]) -
                 area_below(f.node_y(3), p.y[i], p.radius[i]);
  }
  const double slab_area = s.box.lx * f.slab_width();
  double sum = 0.0;
  for (double phi : fluid.volume_fraction()) sum += phi * slab_area;
  EXPECT_NEAR(sum, inside, 1e-10 * inside);
  EXPECT_NEAR(fluid.volume_fraction()[3] * slab_area, in_slab_3, 1e-12 * slab_area);
  // The wall layers count: half of each wall grain lies inside the gap.
  double wall_half = 0.0;
  for (const WallBody* w : {&s.walls.bottom, &s.walls.top})
    for (std::uint32_t i : w->grains) wall_half += 0.5 * pi * p.radius[i] * p.radius[i];
  EXPECT_GT(fluid.volume_fraction()[0] * slab_area, 0.5 * wall_half);
  EXPECT_EQ(fluid.capped_slabs(), 0);
}

TEST(CoupledStep, VolumeFractionOfThinSlabsIsAveragedOverOneDiameter) {
  // Slabs of height 0.05: phi is averaged over the 21 slabs (1.05 d) centred on each slab, so a
  // row of touching unit disks along y = 5 shows its band fraction, not the line fraction ~ 1.
  Scene row = walled_box(10.0, 0.0);
  for (int k = 0; k < 10; ++k) row.particles.add(0.5 + k, 5.0, 1.0, Kind::bulk);
  StepPipeline pipeline;
  row.dt = 1e-3;
  scenes::finish(row, pipeline);
  FluidCoupling thin(fluid_params(1.0, kNever, 1, 200), DragParams{1.0}, row);
  const double band_lo = 5.0 - 0.525, band_hi = 5.0 + 0.525;  // slab 100 = [5, 5.05] +- 10
  const double expected = 10.0 *
                          (area_below(band_hi + 0.025, 5.0, 0.5) -
                           area_below(band_lo + 0.025, 5.0, 0.5)) /
                          (10.0 * 1.05);
  EXPECT_NEAR(thin.volume_fraction()[100], expected, 1e-12);
  EXPECT_EQ(thin.capped_slabs(), 0);
  // Twice as many disks, overlapping by half: more solid than space, capped.
  for (int k = 0; k < 10; ++k) row.particles.add(1.0 + k, 5.0, 1.0, Kind::bulk);
  scenes::finish(row, pipeline);
  FluidCoupling dense(fluid_params(1.0, kNever, 1, 200), DragParams{1.0}, row);
  EXPECT_GT(dense.capped_slabs(), 0);
  EXPECT_EQ(dense.volume_fraction()[100], FluidCoupling::max_volume_fraction);
}

TEST(CoupledStep, SphereVolumeReadingWeightsEachGrainByTwoThirdsOfItsDiameter) {
  // A row of disks of diameter 1 and a row of diameter 1.5 (apart): with
  // archimedes_sphere_volume the factor's phi is 2 d/3 times the area fraction at each row
  // (2/3 and 1), while phi(y) stays the area fraction.
  Scene rows = walled_box(12.0, 0.0);
  for (int k = 0; k < 12; ++k) rows.particles.add(0.5 + k, 3.0, 1.0, Kind::bulk);
  for (int k = 0; k < 8; ++k) rows.particles.add(0.75 + 1.5 * k, 7.0, 1.5, Kind::bulk);
  StepPipeline pipeline;
  rows.dt = 1e-3;
  scenes::finish(rows, pipeline);
  DragParams disks{1.0}, spheres{1.0};
  spheres.archimedes_sphere_volume = true;
  const FluidParams fp = fluid_params(1.0, kNever, 1, 10);  // slabs of height 1
  FluidCoupling by_area(fp, disks, rows), by_volume(fp, spheres, rows);
  const Particles& p = rows.particles;
  for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) {
    const double d = 2.0 * p.radius[i];
    const double phi = by_area.volume_fraction()[by_area.profile().slab_of(p.y[i])];
    ASSERT_GT(phi, 0.3);
    EXPECT_NEAR(by_area.drag_coefficient_of(i), 3.0 * pi / (1.0 - phi), 1e-12);
    EXPECT_NEAR(by_volume.drag_coefficient_of(i), 3.0 * pi / (1.0 - 2.0 * d / 3.0 * phi), 1e-12)
        << "grain " << i << " of diameter " << d;
  }
  EXPECT_EQ(by_volume.volume_fraction(), by_area.volume_fraction());
}

TEST(CoupledStep, DryRunIsTheDryStep) {
  // A dry run has no coupling at all; a nearly inviscid one converges to it, with the default
  // profile solved every step (semi_implicit needs no memory at eta_f -> 0, whereas the
  // explicit iteration's gain does not shrink with eta_f, fluid_coupling.hpp).
  CellParams cp;
  cp.n_grains = 120;
  cp.seed = 8;
  const LudingParams c = luding_from_restitution(1e4, 0.9, 0.4);
  EXPECT_EQ(make_fluid_coupling(FluidParams{}, DragParams{}, make_shear_cell(cp)), nullptr);
  // A drag needs a profile with a viscosity, though not the drag's own (fluid_coupling.hpp).
  EXPECT_THROW(make_fluid_coupling(FluidParams{}, DragParams{3.0}, make_shear_cell(cp)),
               std::invalid_argument);
  EXPECT_EQ(make_fluid_coupling(fluid_params(2.0, 200, 10, 10), DragParams{3.0},
                                make_shear_cell(cp))
                ->profile()
                .viscosity(),
            2.0);
  auto run = [&](double eta) {
    Scene s = make_shear_cell(cp);
    s.dt = contact_limited_dt(c, cp.d_min, 1.0 / 50);
    StepPipeline pipeline = scenes::contacts_only(c);
    s.neighbours.build(s.particles, s.box);
    start_shear(s, pipeline, 0.05);
    pipeline.fluid = make_fluid_coupling(fluid_params(eta, 1, 1, 10), DragParams{eta}, s);
    EXPECT_EQ(pipeline.fluid == nullptr, eta == 0.0);
    for (int k = 0; k < 2000; ++k) advance(s, pipeline);
    if (eta == 0.0) {
      EXPECT_EQ(pipeline.drag_power, 0.0);
      EXPECT_EQ(pipeline.fluid_power, 0.0);
    }
    return s.particles;
  };
  const Particles dry = run(0.0), wet = run(1e-12);
  double worst = 0.0;
  for (std::size_t i = 0; i < dry.size(); ++i) {
    ASSERT_TRUE(std::isfinite(wet.x[i]) && std::isfinite(wet.vx[i]));
    worst = std::max({worst, std::abs(dry.y[i] - wet.y[i]), std::abs(dry.vx[i] - wet.vx[i])});
  }
  EXPECT_LT(worst, 1e-8);
}

}  // namespace
}  // namespace densus
