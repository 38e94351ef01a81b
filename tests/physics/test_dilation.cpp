// The viscous start-up transient (run protocol, dilation_strain; preparation.hpp).
// A packing jammed at rest dilates when sheared. In the paper's fluid, which has no vertical
// velocity, every grain's drag (times 1/(1 - phi) with Archimedes) resists that dilation, so the
// gap opens on a Darcy time ~ eta_f N H / L_x; meanwhile the grains carry the imposed load plus
// the drag of the rising column, sigma_yy grows towards the bottom and the flow localises.
// Steady state has no mean vertical flow, hence a uniform sigma_yy = P. This test shears a
// viscous point (I/J = 0.1, I = 0.01, J = 0.1; 200 grains) for half a strain: with the
// protocol's free dilation first, the central band carries P; without it, it carries twice P.
#include <gtest/gtest.h>

#include <filesystem>

#include "engine/io/h5.hpp"
#include "engine/run.hpp"

using namespace densus;

namespace {
double band_pressure(double dilation_strain, const std::string& name) {
  RunParams p;
  p.I_over_J = 0.1;
  p.inertial_number = 0.01;
  p.n_grains = 200;
  p.band_margin = 3.0;
  p.strain = 0.5;
  p.sample_strain = 0.01;
  p.dilation_strain = dilation_strain;
  const auto dir = std::filesystem::temp_directory_path() / "densus_test_dilation";
  std::filesystem::create_directories(dir);
  p.output = (dir / (name + ".h5")).string();
  std::filesystem::remove(checkpoint_path(p));
  run_point(p);
  H5Reader r(p.output);
  // The fluid's own stress follows the grains' shear rate: the fluid moves with them on
  // average (no-slip through the drag), tau^f = eta_f du_f/dy ~ eta_f gamma_dot of the band.
  const std::vector<double> tau_f = r.dataset_doubles("band/fluid_shear_stress");
  const std::vector<double> rate = r.dataset_doubles("band/shear_rate");
  double sum_tau = 0.0, sum_rate = 0.0;
  for (std::size_t k = tau_f.size() / 2; k < tau_f.size(); ++k) {
    sum_tau += tau_f[k];
    sum_rate += rate[k];
  }
  EXPECT_NEAR(sum_tau / (10.0 * sum_rate), 1.0, 0.25) << name;  // eta_f = 1/(I/J) = 10
  const std::vector<double> P = r.dataset_doubles("band/pressure");
  double sum = 0.0;
  for (double v : P) sum += v;
  return sum / static_cast<double>(P.size());
}
}  // namespace

TEST(Dilation, ViscousPointCarriesTheImposedPressureAfterFreeDilation) {
  const double with = band_pressure(0.5, "free_dilation");
  const double without = band_pressure(0.0, "darcy_transient");
  std::printf("band pressure over the first half strain: %.3f with free dilation first, "
              "%.3f without (imposed P = 1)\n", with, without);
  EXPECT_NEAR(with, 1.0, 0.15);
  EXPECT_GT(without, 1.5);  // the Darcy transient the preparation removes
}
