// Pressure control of the top wall (engine/walls.hpp): the load equals P L_x in a static
// packing and on average under shear, and after a jump of P the wall settles without
// sustained oscillation and without lag.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "engine/contact_forces.hpp"
#include "engine/preparation.hpp"

using namespace densus;

namespace {
struct Cell {
  Scene scene;
  StepPipeline pipeline;
};

Cell jammed_cell(std::size_t n, std::uint64_t seed) {
  CellParams cp;
  cp.n_grains = n;
  cp.seed = seed;
  Cell c{make_shear_cell(cp), {}};
  const LudingParams contact = luding_from_restitution(1e4, 0.9, 0.4);
  c.scene.dt = contact_limited_dt(contact, cp.d_min, 1.0 / 50);
  c.pipeline.add(std::make_unique<ContactForces>(contact));
  compress_to_jammed(c.scene, c.pipeline, CompressParams{});
  return c;
}

/// Mean loads of both walls over `time`, in units of P L_x.
std::pair<double, double> mean_loads(Cell& c, double time) {
  Scene& s = c.scene;
  double top = 0.0, bottom = 0.0;
  long n = 0;
  const double t_end = s.time + time;
  while (s.time < t_end) {
    advance(s, c.pipeline);
    top += s.walls.top.fy;
    bottom += -s.walls.bottom.fy;
    ++n;
  }
  const double load = s.walls.pressure * s.box.lx;
  return {top / n / load, bottom / n / load};
}
}  // namespace

TEST(PressureControl, StaticPackingCarriesTheImposedLoad) {
  Cell c = jammed_cell(300, 3);
  const auto [top, bottom] = mean_loads(c, 5.0);
  EXPECT_NEAR(top, 1.0, 0.01);
  EXPECT_NEAR(bottom, 1.0, 0.01);  // transmitted through the packing to the fixed wall
}

TEST(PressureControl, PressureJumpSettlesWithoutOscillationOrLag) {
  Cell c = jammed_cell(300, 4);
  Scene& s = c.scene;
  const double gap0 = s.walls.gap();
  s.walls.pressure = 1.2;
  // Settling time: the wall mode's period is ~2 pi sqrt(M H/(kn L_x)) ~ 0.2 here; contacts
  // damp it. Within 2 time units (< 1/gamma_dot for every I of the paper) it must be done.
  mean_loads(c, 2.0);
  const auto [top, bottom] = mean_loads(c, 3.0);
  EXPECT_NEAR(top, 1.0, 0.01);
  EXPECT_NEAR(bottom, 1.0, 0.01);
  // No sustained oscillation: the gap is steady to 1e-3 d over the last time unit.
  double lo = 1e300, hi = -1e300;
  const double t_end = s.time + 1.0;
  while (s.time < t_end) {
    advance(s, c.pipeline);
    lo = std::min(lo, s.walls.gap());
    hi = std::max(hi, s.walls.gap());
  }
  EXPECT_LT(hi - lo, 1e-3);
  EXPECT_LT(s.walls.gap(), gap0);  // a higher load compacts the packing
}

TEST(PressureControl, ShearedCellCarriesTheImposedLoadOnAverage) {
  Cell c = jammed_cell(300, 5);
  Scene& s = c.scene;
  start_shear(s, c.pipeline, 0.1);
  const double t_transient = 1.0 / 0.1;  // one strain
  mean_loads(c, t_transient);
  // Short windows fluctuate by tens of %; judge the controlled (top) load on two strains.
  // The bottom load differs from it by the change of the bulk's vertical momentum (a slow
  // bouncing of the packing between the walls): check that balance exactly instead.
  auto momentum_y = [&] {
    double p = 0.0;
    for (std::size_t i = s.particles.bulk_begin; i < s.particles.bulk_end; ++i)
      p += s.particles.mass[i] * s.particles.vy[i];
    return p;
  };
  const double p0 = momentum_y(), t0 = s.time;
  const auto [top, bottom] = mean_loads(c, 2.0 * t_transient);
  const double load = s.walls.pressure * s.box.lx, duration = s.time - t0;
  EXPECT_NEAR(top, 1.0, 0.02);
  EXPECT_NEAR((bottom - top) * load * duration, momentum_y() - p0, 1e-3 * load * duration);
}
