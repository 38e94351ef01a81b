// Hard cases for the dry engine (issue 9): stiff contacts, a frictionless gas-like flow with
// e = 0.1, a wall grain overlapping a bulk grain at the start, a sudden 10x jump of the
// imposed pressure, and the guard stopping a run that stops being physical.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "engine/contact_forces.hpp"
#include "engine/guard.hpp"
#include "engine/io/h5.hpp"
#include "engine/preparation.hpp"
#include "engine/run.hpp"
#include "tests/support/shear_cell.hpp"

using namespace densus;

namespace {
using scenes::ShearCell;
using scenes::ShearCellSpec;

ShearCellSpec dry_cell(std::size_t n, double kn, double e, double mu_p, double rate) {
  ShearCellSpec spec;
  spec.n_grains = n;
  spec.seed = 2;
  spec.kn = kn;
  spec.restitution = e;
  spec.mu_p = mu_p;
  spec.shear_rate = rate;
  return spec;
}

/// Shears the cell for `strain`; returns the mean wall friction and the largest overlap seen.
std::pair<double, double> shear(ShearCell& c, double strain) {
  Scene& s = c.s;
  double tau = 0.0, p = 0.0, worst = 0.0;
  const double s0 = s.strain;
  while (s.strain - s0 < strain) {
    advance(s, c.pipeline);
    if (s.strain - s0 > 0.3 * strain) {
      tau += -s.walls.top.fx;
      p += s.walls.top.fy;
    }
    worst = std::max(worst, c.contacts().max_relative_overlap);
  }
  check_state("test", s, c.contacts());
  return {tau / p, worst};
}

/// A loose cell of 60 grains, not compressed, for the guard.
struct LooseCell {
  Scene scene;
  StepPipeline pipeline;
  ContactForces* contacts;
  LooseCell() {
    CellParams cp;
    cp.n_grains = 60;
    cp.seed = 2;
    scene = make_shear_cell(cp);
    const LudingParams contact = luding_from_restitution(1e4, 0.9, 0.4);
    scene.dt = contact_limited_dt(contact, cp.d_min, 0.02);
    pipeline.add(std::make_unique<ContactForces>(contact));
    contacts = pipeline.find<ContactForces>();
  }
};
}  // namespace

TEST(HardCases, StiffContactsKn1e5) {
  ShearCell c(dry_cell(200, 1e5, 0.9, 0.4, 0.1));
  const auto [mu, overlap] = shear(c, 1.5);
  EXPECT_LT(overlap, 5e-3);  // P/kn ~ 1e-5; collisions at I = 0.1 stay far below 1 % of d
  EXPECT_GT(mu, 0.2);
  EXPECT_LT(mu, 0.7);
}

TEST(HardCases, FrictionlessGasLikeFlowAtHighI) {
  // mu_p = 0, e = 0.1, I = 0.5: dilute collisional flow, long free flights, hard impacts.
  ShearCell c(dry_cell(200, 1e4, 0.1, 0.0, 0.5));
  const double gap0 = c.s.walls.gap();
  const auto [mu, overlap] = shear(c, 2.0);
  // Impacts at up to the wall speed V = I H ~ 9 give delta ~ V sqrt(m12/kn) ~ 3e-2 d for
  // the smallest pair: bounded by the physics of a soft contact at this I, not blowing up.
  EXPECT_LT(overlap, 0.05);
  EXPECT_GT(c.s.walls.gap(), gap0);  // the flow dilates
  EXPECT_TRUE(std::isfinite(mu));
}

TEST(HardCases, WallGrainOverlappingABulkGrainAtTheStart) {
  ShearCellSpec spec = dry_cell(150, 1e4, 0.9, 0.4, 0.01);
  spec.before_compress = [](Scene& scene) {  // a bulk grain 30 % of a diameter into a wall grain
    Particles& p = scene.particles;
    const std::uint32_t w = scene.walls.bottom.grains[3];
    const std::size_t b = p.bulk_begin;
    p.x[b] = p.x[w];
    p.y[b] = p.y[w] + (p.radius[w] + p.radius[b]) - 0.3 * 2 * std::min(p.radius[w], p.radius[b]);
  };
  ShearCell c(spec);  // compressed, then the forces of the jammed packing evaluated
  check_state("test", c.s, c.contacts());
  EXPECT_LT(c.contacts().max_relative_overlap, 0.01);  // resolved, nothing blew up
}

TEST(HardCases, SuddenTenfoldPressureJump) {
  ShearCell c(dry_cell(200, 1e4, 0.9, 0.4, 0.05));
  Scene& s = c.s;
  for (int k = 0; k < 20000; ++k) advance(s, c.pipeline);
  const double gap0 = s.walls.gap();
  s.walls.pressure = 10.0;
  double worst = 0.0, load = 0.0;
  long n = 0;
  for (int k = 0; k < 100000; ++k) {
    advance(s, c.pipeline);
    worst = std::max(worst, c.contacts().max_relative_overlap);
    if (k > 50000) {
      load += s.walls.top.fy;
      ++n;
    }
  }
  check_state("test", s, c.contacts());
  EXPECT_LT(worst, 0.02);  // 10 P / kn = 1e-3, impacts of the settling wall included
  EXPECT_LT(s.walls.gap(), gap0);
  EXPECT_NEAR(load / n / (10.0 * s.box.lx), 1.0, 0.03);
}

TEST(Guard, StopsOnNonFiniteStateNamingPointStepAndGrain) {
  LooseCell c;
  Scene& s = c.scene;
  s.neighbours.build(s.particles, s.box);
  compute_forces(s, c.pipeline);
  s.particles.vx[s.particles.bulk_begin + 5] = std::nan("");
  try {
    check_state("fig2/p7", s, *c.contacts);
    FAIL() << "no exception";
  } catch (const UnstableRun& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("fig2/p7"), std::string::npos) << m;
    EXPECT_NE(m.find("step 0"), std::string::npos) << m;
    EXPECT_NE(m.find("grain " + std::to_string(s.particles.bulk_begin + 5)), std::string::npos)
        << m;
  }
}

TEST(Guard, StopsOnRunawayOverlapAndPressureControl) {
  LooseCell c;
  Scene& s = c.scene;
  c.contacts->max_relative_overlap = 0.5;
  EXPECT_THROW(check_state("p", s, *c.contacts), UnstableRun);
  c.contacts->max_relative_overlap = 0.0;
  s.walls.top.y = s.walls.bottom.y - 1.0;
  EXPECT_THROW(check_state("p", s, *c.contacts), UnstableRun);
}
