// The band's particle stress (engine/observers/band_observer.hpp) in a static packing
// compressed under P = 1: with no flow, force balance makes sigma_yy equal the wall load on
// every horizontal plane, and sigma_xy equal the shear traction of the walls. A frictional
// packing jammed from random velocities keeps a small residual shear stress (here ~0.02 P,
// far below yield mu_c ~ 0.28): what must vanish is its difference from the walls' traction,
// and it must stay small. Checked on the band and on every profile bin.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "engine/contact_forces.hpp"
#include "engine/observers/band_observer.hpp"
#include "engine/preparation.hpp"

using namespace densus;

namespace {
double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
}  // namespace

TEST(StaticStress, BandStressEqualsTheImposedWallPressure) {
  CellParams cp;
  cp.n_grains = 300;
  cp.seed = 3;
  Scene s = make_shear_cell(cp);
  const LudingParams law = luding_from_restitution(1e4, 0.9, 0.4);
  s.dt = contact_limited_dt(law, cp.d_min, 1.0 / 50);
  StepPipeline pipeline;
  pipeline.add(std::make_unique<ContactForces>(law));
  ContactForces& contacts = *pipeline.find<ContactForces>();
  compress_to_jammed(s, pipeline, CompressParams{});
  ASSERT_DOUBLE_EQ(s.walls.pressure, 1.0);

  contacts.set_record_pairs(true);
  BandObserver band;  // margin 5 d
  const double t_end = s.time + 4.0;
  double wall_normal = 0.0, wall_shear = 0.0;  // the walls' tractions, same samples
  while (s.time < t_end) {
    advance(s, pipeline);
    if (s.step % 10 == 0) {
      band.sample(s, contacts);
      wall_normal += 0.5 * (s.walls.top.fy - s.walls.bottom.fy) / s.box.lx;
      wall_shear += 0.5 * (s.walls.bottom.fx - s.walls.top.fx) / s.box.lx;
    }
  }
  ASSERT_GT(band.size(), 1000u);
  const double h_b = mean(band.series.at("band_height"));
  ASSERT_GT(h_b, 5.0);  // a band of several diameters, well inside the ~17 d gap
  const double pressure = mean(band.series.at("pressure"));
  const double shear = mean(band.series.at("shear_stress"));
  wall_normal /= static_cast<double>(band.size());
  wall_shear /= static_cast<double>(band.size());
  EXPECT_NEAR(pressure, 1.0, 0.02);
  EXPECT_NEAR(pressure, wall_normal, 1e-3);
  EXPECT_NEAR(shear, wall_shear, 1e-3);
  EXPECT_LT(std::abs(shear), 0.05);
  EXPECT_LT(mean(band.series.at("pressure_kinetic")), 1e-4);  // static: contacts carry it
  EXPECT_LT(std::abs(mean(band.series.at("shear_rate"))), 1e-4);
  // A jammed frictional packing: phi near random close packing, 3 to 4 contacts per grain.
  const double phi = mean(band.series.at("phi"));
  EXPECT_GT(phi, 0.78);
  EXPECT_LT(phi, 0.86);
  const double z = mean(band.series.at("contacts_per_grain"));
  EXPECT_GT(z, 2.0);  // rattlers included
  EXPECT_LT(z, 4.5);

  // The same balance holds on every plane across the gap, walls' neighbourhood included.
  const auto prof = band.profiles();
  const auto& syy = prof.at("sigma_yy");
  const auto& sxy = prof.at("sigma_xy");
  for (std::size_t b = 0; b < syy.size(); ++b) {
    EXPECT_NEAR(syy[b], wall_normal, 1e-3) << "bin " << b << " at y = " << prof.at("y")[b];
    EXPECT_NEAR(-sxy[b], wall_shear, 1e-3) << "bin " << b;
  }
  RecordProperty("pressure", std::to_string(pressure));
  RecordProperty("shear_stress", std::to_string(shear));
  std::printf("h_b = %.3f  P^p = %.5f (walls %.5f)  tau^p = %.5f (walls %.5f)  phi = %.4f  "
              "Z = %.3f  sliding = %.4f  samples = %zu\n",
              h_b, pressure, wall_normal, shear, wall_shear, phi, z,
              mean(band.series.at("sliding_fraction")), band.size());
  for (std::size_t b = 0; b < syy.size(); ++b)
    std::printf("  y = %6.2f  phi = %.3f  sigma_yy = %.4f  sigma_xy = %+.1e  sigma_xx = %.4f\n",
                prof.at("y")[b], prof.at("phi")[b], syy[b], sxy[b], prof.at("sigma_xx")[b]);
}
