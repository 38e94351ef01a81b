// Band observables (engine/observers/band_observer.hpp) on constructed configurations with
// known answers: circle-strip areas, phi of lattices, the shear-rate fit, the pair stress with
// its segment shares; and the opt-in pair record of the contact term leaving forces untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "engine/contact_forces.hpp"
#include "engine/observers/band_geometry.hpp"
#include "engine/observers/band_observer.hpp"
#include "engine/preparation.hpp"
#include "engine/units.hpp"

using namespace densus;

namespace {
/// An empty cell of period lx between wall centre lines 0 and H; grains are added as bulk.
Scene empty_cell(double lx, double gap) {
  Scene s;
  s.box.lx = lx;
  s.walls.bottom.y = 0.0;
  s.walls.top.y = gap;
  return s;
}

void add_bulk(Scene& s, double x, double y, double d) {
  Particles& p = s.particles;
  p.add(x, y, d, Kind::bulk);
  p.bulk_begin = 0;
  p.bulk_end = p.size();
}

/// Small random vertical velocities: a positive kinetic pressure so that a sample has an I.
void stir(Scene& s, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (double& v : s.particles.vy) v = u(rng);
}

double segment_area(double r, double h) {  // classic circular segment beyond a chord at h
  return r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h);
}

double last(const BandObserver& b, const std::string& name) { return b.series.at(name).back(); }
}  // namespace

TEST(CircleStrip, MatchesNumericalIntegrationOfTheChord) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 50; ++t) {
    const double r = 0.25 + 0.5 * u(rng), yc = 2.0 * u(rng) - 1.0;
    const double y0 = 2.0 * u(rng) - 1.5, y1 = y0 + 1.5 * u(rng);
    const double lo = std::max(y0, yc - r), hi = std::min(y1, yc + r);
    double integral = 0.0;
    if (hi > lo) {
      const int n = 200000;
      const double h = (hi - lo) / n;
      for (int k = 0; k < n; ++k) {
        const double z = lo + (k + 0.5) * h - yc;
        integral += 2.0 * std::sqrt(std::max(0.0, r * r - z * z)) * h;
      }
    }
    EXPECT_NEAR(disk_strip_area(yc, r, y0, y1), integral, 1e-7) << "case " << t;
  }
}

TEST(CircleStrip, MatchesMonteCarlo) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r = 0.6, yc = 0.1, y0 = -0.2, y1 = 0.45;
  const int n = 2000000;
  int hits = 0;
  for (int k = 0; k < n; ++k) {
    const double x = r * u(rng), y = yc + r * u(rng);
    hits += (x * x + (y - yc) * (y - yc) < r * r) && y >= y0 && y <= y1;
  }
  const double box = 4.0 * r * r, f = double(hits) / n;
  const double sigma = box * std::sqrt(f * (1.0 - f) / n);
  EXPECT_NEAR(disk_strip_area(yc, r, y0, y1), box * f, 4.0 * sigma);
}

TEST(CircleStrip, LimitsAndSegments) {
  const double r = 0.7;
  EXPECT_DOUBLE_EQ(disk_strip_area(0.0, r, -1.0, 1.0), pi * r * r);
  EXPECT_DOUBLE_EQ(disk_strip_area(0.0, r, 0.8, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(disk_strip_area(0.0, r, 1.0, 0.0), 0.0);
  EXPECT_NEAR(disk_strip_area(0.0, r, 0.0, 5.0), 0.5 * pi * r * r, 1e-15);
  for (double h : {0.05, 0.3, 0.69}) {
    EXPECT_NEAR(disk_strip_area(0.0, r, h, 5.0), segment_area(r, h), 1e-14);
    EXPECT_NEAR(disk_strip_area(0.0, r, -5.0, -h), segment_area(r, h), 1e-14);
    EXPECT_NEAR(disk_strip_area(0.0, r, -h, h), pi * r * r - 2.0 * segment_area(r, h), 1e-14);
  }
}

TEST(SegmentShare, InsideOutsideAndStraddling) {
  EXPECT_DOUBLE_EQ(segment_share_in_strip(1.0, 2.0, 0.0, 3.0), 1.0);
  EXPECT_DOUBLE_EQ(segment_share_in_strip(2.0, 1.0, 1.5, 3.0), 0.5);
  EXPECT_DOUBLE_EQ(segment_share_in_strip(1.0, 2.0, 1.25, 1.5), 0.25);
  EXPECT_DOUBLE_EQ(segment_share_in_strip(1.0, 2.0, 2.5, 3.0), 0.0);
  EXPECT_DOUBLE_EQ(segment_share_in_strip(1.0, 1.0, 1.0, 2.0), 1.0);  // half-open strip
  EXPECT_DOUBLE_EQ(segment_share_in_strip(2.0, 2.0, 1.0, 2.0), 0.0);
}

TEST(BandPhi, SquareLatticeInsideAndRowsCutByTheEdges) {
  // Band [5, 25) of a 10 x 30 cell: 18 full rows of unit disks, one row centred on the lower
  // edge (half inside), one row 0.2 above the upper edge (a segment inside).
  Scene s = empty_cell(10.0, 30.0);
  for (int row = 0; row < 18; ++row)
    for (int c = 0; c < 10; ++c) add_bulk(s, c + 0.5, 6.5 + row, 1.0);
  for (int c = 0; c < 10; ++c) {
    add_bulk(s, c + 0.5, 5.0, 1.0);
    add_bulk(s, c + 0.5, 25.2, 1.0);
  }
  stir(s, 1);
  BandObserver band;
  band.sample(s, PairForces{});
  const double r = 0.5;
  const double solid = 180 * pi * r * r + 10 * 0.5 * pi * r * r + 10 * segment_area(r, 0.2);
  EXPECT_NEAR(last(band, "phi"), solid / (10.0 * 20.0), 1e-14);
  EXPECT_DOUBLE_EQ(last(band, "band_height"), 20.0);
}

TEST(BandPhi, HexagonalLatticeGivesPiOverTwoRootThree) {
  // Touching unit disks on a triangular lattice; a band of a whole number of row spacings
  // holds exactly the lattice's density wherever the lattice sits.
  const double row = std::sqrt(3.0) / 2.0, gap = 40.0;
  BandParams bp;
  bp.margin = 0.5 * (gap - 34 * row);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 5; ++t) {
    Scene s = empty_cell(12.0, gap);
    const double y_shift = row * u(rng), x_shift = u(rng);
    for (int k = 0; k * row < gap; ++k)
      for (int c = 0; c < 12; ++c)
        add_bulk(s, std::fmod(c + 0.5 * (k % 2) + x_shift, 12.0), y_shift + k * row, 1.0);
    stir(s, t);
    BandObserver band(bp);
    band.sample(s, PairForces{});
    EXPECT_NEAR(last(band, "phi"), pi / (2.0 * std::sqrt(3.0)), 1e-12) << "shift " << y_shift;
  }
}

TEST(BandFit, RecoversAnImposedLinearProfile) {
  // Polydisperse grains anywhere in the gap; inside the band v_x = a + g y exactly, outside
  // anything. The fit must return g, and the kinetic shear stress must vanish.
  Scene s = empty_cell(15.0, 30.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double a = 0.3, g = 0.07;
  for (int k = 0; k < 400; ++k) add_bulk(s, 15.0 * u(rng), 30.0 * u(rng), 0.5 + u(rng));
  stir(s, 2);
  Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i)
    p.vx[i] = (p.y[i] >= 5.0 && p.y[i] < 25.0) ? a + g * p.y[i] : 5.0 * (u(rng) - 0.5);
  BandParams bp;
  bp.viscosity = 2.0;
  bp.alpha = 0.6;
  BandObserver band(bp);
  band.sample(s, PairForces{});
  const double gd = last(band, "shear_rate"), P = last(band, "pressure");
  EXPECT_NEAR(gd, g, 1e-14);
  EXPECT_NEAR(last(band, "shear_stress_kinetic"), 0.0, 1e-15);
  EXPECT_GT(P, 0.0);
  EXPECT_DOUBLE_EQ(P, last(band, "pressure_kinetic"));
  const double I = gd / std::sqrt(P), J = 2.0 * gd / P;
  EXPECT_NEAR(last(band, "inertial_number"), I, 1e-14);
  EXPECT_NEAR(last(band, "viscous_number"), J, 1e-14);
  EXPECT_NEAR(last(band, "K"), J + 0.6 * I * I, 1e-14);
  EXPECT_NEAR(last(band, "stokes_number"), I * I / J, 1e-13);
}

TEST(BandFit, DryRunHasNoStokesNumberAndZeroJ) {
  Scene s = empty_cell(10.0, 30.0);
  for (int k = 0; k < 40; ++k) add_bulk(s, (k % 10) + 0.5, 6.0 + 2.0 * (k / 10), 1.0);
  stir(s, 4);
  BandObserver band;
  band.sample(s, PairForces{});
  EXPECT_EQ(band.series.count("stokes_number"), 0u);
  EXPECT_EQ(last(band, "viscous_number"), 0.0);
  for (const auto& [name, values] : band.series) {
    EXPECT_TRUE(std::isfinite(values.back())) << name;
    EXPECT_NO_THROW(BandObserver::doc(name)) << name;
  }
}

TEST(BandStress, PairVirialWithSegmentSharesAndContactCounts) {
  // Band [5, 25) in a 10 x 30 cell. Pair A: two touching grains inside the band, one above
  // the other. Pair B: straddles the lower edge, 1/4 of its segment inside, sliding, with its
  // contact point outside the band.
  Scene s = empty_cell(10.0, 30.0);
  add_bulk(s, 2.0, 10.0, 1.0);   // 0
  add_bulk(s, 2.3, 10.95, 1.0);  // 1, above 0, overlapping a little
  add_bulk(s, 7.0, 4.25, 1.0);   // 2
  add_bulk(s, 7.0, 5.25, 1.1);   // 3, above 2: segment 4.25..5.25, 1/4 in the band
  PairForces pf;
  auto add_pair = [&](std::uint32_t i, std::uint32_t j, double fx, double fy, bool slide) {
    pf.i.push_back(i);
    pf.j.push_back(j);
    pf.fx.push_back(fx);
    pf.fy.push_back(fy);
    pf.sliding.push_back(slide);
  };
  add_pair(1, 0, -0.2, 3.0, false);  // force on 1 (upper): repulsive, dragged along -x
  add_pair(3, 2, -0.4, 2.0, true);
  BandObserver band;
  band.sample(s, pf);
  const double area = 10.0 * 20.0;
  const double yy = (3.0 * 0.95 + 0.25 * 2.0 * 1.0) / area;
  const double xy = (-0.2 * 0.95 + 0.25 * -0.4 * 1.0) / area;  // f_x r_y
  const double xx = (-0.2 * 0.3) / area;                       // pair B has r_x = 0
  EXPECT_NEAR(last(band, "pressure"), yy, 1e-15);               // no velocities: no kinetic part
  EXPECT_NEAR(last(band, "shear_stress"), -xy, 1e-15);
  // The lower grains hold the upper ones back (f_x < 0 on the upper): the sense of a shear
  // with the top wall moving along +x, so tau > 0.
  EXPECT_GT(last(band, "shear_stress"), 0.0);
  EXPECT_NEAR(last(band, "sigma_xx"), xx, 1e-15);
  EXPECT_NEAR(last(band, "mu"), -xy / yy, 1e-13);
  // Grains 0, 1 (one contact each) and 3 (one contact) are centred in the band; 2 is not.
  EXPECT_NEAR(last(band, "contacts_per_grain"), 1.0, 1e-15);
  // Pair B's contact point (y ~ 4.73) is below the band: only pair A counts, not sliding.
  EXPECT_EQ(last(band, "sliding_fraction"), 0.0);

  // Profiles, one bin per d: each pair's virial spread over the bins its segment crosses;
  // the sum over bins times the bin area is the whole virial.
  const auto prof = band.profiles();
  ASSERT_EQ(prof.at("sigma_yy").size(), 30u);
  double total_yy = 0.0;
  for (double v : prof.at("sigma_yy")) total_yy += v * 10.0 * 1.0;
  EXPECT_NEAR(total_yy, 3.0 * 0.95 + 2.0 * 1.0, 1e-13);
  EXPECT_NEAR(prof.at("sigma_yy")[4] * 10.0, 2.0 * 0.75, 1e-14);   // B in [4, 5)
  EXPECT_NEAR(prof.at("sigma_yy")[10] * 10.0, 3.0 * 0.95, 1e-14);  // A in [10, 11)
  EXPECT_NEAR(prof.at("y")[10], 10.5, 1e-14);
}

TEST(BandStress, APullingBandIsSampledWithItsRatiosZero) {
  // Two grains at rest in the band whose dashpot pulls them together at the end of a
  // collision (f_n = kn delta - beta_n v_n < 0): P^p < 0, as a band of few contacts shows at
  // high I with e <= 0.5. The sample is kept (P, tau enter the ratios of means); mu, I and J,
  // undefined for it, are 0. A non-finite pressure still stops the run.
  Scene s = empty_cell(10.0, 30.0);
  add_bulk(s, 2.0, 10.0, 1.0);
  add_bulk(s, 2.0, 10.95, 1.0);
  PairForces pf;
  pf.i = {1};
  pf.j = {0};
  pf.fx = {0.1};
  pf.fy = {-2.0};  // on the upper grain, towards the lower one: attractive
  pf.sliding = {false};
  BandObserver band;
  ASSERT_NO_THROW(band.sample(s, pf));
  EXPECT_LT(last(band, "pressure"), 0.0);
  EXPECT_NEAR(last(band, "pressure"), -2.0 * 0.95 / 200.0, 1e-15);
  EXPECT_EQ(last(band, "mu"), 0.0);
  EXPECT_EQ(last(band, "inertial_number"), 0.0);
  EXPECT_EQ(last(band, "viscous_number"), 0.0);
  pf.fy = {std::nan("")};
  EXPECT_THROW(band.sample(s, pf), std::runtime_error);
}

TEST(BandStress, ExtraPairTermAddsItsOwnPart) {
  Scene s = empty_cell(10.0, 30.0);
  add_bulk(s, 2.0, 10.0, 1.0);
  add_bulk(s, 2.0, 11.0, 1.0);
  PairForces contacts, lubrication;
  for (PairForces* pf : {&contacts, &lubrication}) {
    pf->i.push_back(1);
    pf->j.push_back(0);
    pf->fx.push_back(0.0);
    pf->fy.push_back(pf == &contacts ? 1.0 : 0.5);
  }
  const NamedPairForces extra[] = {{"lubrication", &lubrication}};
  BandObserver band;
  band.sample(s, contacts, extra);
  EXPECT_NEAR(last(band, "pressure"), 1.5 / 200.0, 1e-16);
  EXPECT_NEAR(last(band, "pressure_contact"), 1.0 / 200.0, 1e-16);
  EXPECT_NEAR(last(band, "pressure_lubrication"), 0.5 / 200.0, 1e-16);
  EXPECT_NE(BandObserver::doc("shear_stress_lubrication").find("lubrication"), std::string::npos);
}

TEST(BandObserver, RefusesAThinBandAndBadParameters) {
  Scene s = empty_cell(10.0, 11.5);
  for (int k = 0; k < 10; ++k) add_bulk(s, k + 0.5, 5.7, 1.0);
  stir(s, 9);
  BandObserver band;
  EXPECT_THROW(band.sample(s, PairForces{}), std::runtime_error);  // h_b = 1.5 < 2
  BandParams bad;
  bad.margin = -1.0;
  EXPECT_THROW(BandObserver{bad}, std::invalid_argument);
  bad = {};
  bad.viscosity = -1.0;
  EXPECT_THROW(BandObserver{bad}, std::invalid_argument);
}

TEST(BandObserver, ProfilesSkipTheBlocksBeforeTheFirstSample) {
  Scene s = empty_cell(10.0, 30.0);
  for (int k = 0; k < 40; ++k) add_bulk(s, (k % 10) + 0.5, 6.0 + 2.0 * (k / 10), 1.0);
  stir(s, 4);
  BandParams bp;
  bp.profile_block = 4;
  BandObserver band(bp);
  for (int k = 0; k < 10; ++k) {
    for (double& v : s.particles.vx) v = k < 4 ? 1.0 : 2.0;  // transient, then steady
    band.sample(s, PairForces{});
  }
  EXPECT_EQ(band.size(), 10u);
  EXPECT_EQ(band.profiles().at("samples")[0], 10.0);
  const auto steady = band.profiles(4);
  EXPECT_EQ(steady.at("samples")[0], 6.0);  // blocks of 4 starting at 4 and 8
  EXPECT_DOUBLE_EQ(steady.at("u_p")[6], 2.0);
  EXPECT_EQ(steady.at("u_p")[20], 0.0);  // a bin no grain ever entered
}

namespace {
struct Cell {
  Scene scene;
  StepPipeline pipeline;
  ContactForces* contacts;
};

Cell sheared_cell(const Scene& prepared, const LudingParams& law, bool record) {
  Cell c{prepared, {}, nullptr};
  c.pipeline.add(std::make_unique<ContactForces>(law));
  c.contacts = c.pipeline.find<ContactForces>();
  c.contacts->set_record_pairs(record);
  return c;
}
}  // namespace

TEST(ContactPairRecord, LeavesTheDynamicsBitIdenticalAndReproducesTheForces) {
  CellParams cp;
  cp.n_grains = 120;
  cp.seed = 8;
  Scene s = make_shear_cell(cp);
  const LudingParams law = luding_from_restitution(1e4, 0.9, 0.4);
  s.dt = contact_limited_dt(law, cp.d_min, 1.0 / 50);
  {
    StepPipeline prep;
    prep.add(std::make_unique<ContactForces>(law));
    CompressParams loose;
    loose.ke_per_grain = 1e-4;
    loose.load_tolerance = 0.05;
    compress_to_jammed(s, prep, loose);
    start_shear(s, prep, 0.1);
  }
  Cell off = sheared_cell(s, law, false), on = sheared_cell(s, law, true);
  double power_off = 0.0, power_on = 0.0;
  for (int k = 0; k < 2000; ++k) {
    advance(off.scene, off.pipeline);
    advance(on.scene, on.pipeline);
    power_off += off.pipeline.power[0];
    power_on += on.pipeline.power[0];
  }
  const Particles &a = off.scene.particles, &b = on.scene.particles;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.x[i], b.x[i]);
    ASSERT_EQ(a.y[i], b.y[i]);
    ASSERT_EQ(a.vx[i], b.vx[i]);
    ASSERT_EQ(a.vy[i], b.vy[i]);
    ASSERT_EQ(a.omega[i], b.omega[i]);
    ASSERT_EQ(off.scene.forces.fx[i], on.scene.forces.fx[i]);
    ASSERT_EQ(off.scene.forces.torque[i], on.scene.forces.torque[i]);
  }
  EXPECT_EQ(off.scene.walls.top.y, on.scene.walls.top.y);
  EXPECT_EQ(power_off, power_on);
  EXPECT_EQ(off.contacts->contacts, on.contacts->contacts);
  EXPECT_FALSE(off.contacts->has_pairs());
  EXPECT_THROW(off.contacts->pairs(), std::logic_error);

  // The record is the evaluation: summing its pair forces rebuilds the accumulated forces.
  const PairForces& pf = on.contacts->pairs();
  ASSERT_EQ(pf.size(), on.contacts->contacts);
  ASSERT_GT(pf.size(), cp.n_grains / 4);  // a sheared packing: many touching pairs
  std::size_t slides = 0;
  for (auto v : pf.sliding) slides += v;
  EXPECT_EQ(slides, on.contacts->sliding);
  EXPECT_GT(slides, 0u);
  std::vector<double> fx(b.size(), 0.0), fy(b.size(), 0.0);
  for (std::size_t k = 0; k < pf.size(); ++k) {
    fx[pf.i[k]] += pf.fx[k];
    fy[pf.i[k]] += pf.fy[k];
    fx[pf.j[k]] -= pf.fx[k];
    fy[pf.j[k]] -= pf.fy[k];
  }
  for (std::size_t i = 0; i < b.size(); ++i) {
    ASSERT_EQ(fx[i], on.scene.forces.fx[i]);
    ASSERT_EQ(fy[i], on.scene.forces.fy[i]);
  }
}
