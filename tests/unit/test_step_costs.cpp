// The runner's cost per particle-step from finished results (campaigns/runner/step_costs.hpp):
// the median of each kind once it has enough runs, the default otherwise, and nothing taken
// from incomplete results, states or checkpoints; and the share of its strain cap a run with
// error targets is expected to take, from the finished ones near its I.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>

#include "campaigns/runner/point.hpp"
#include "campaigns/runner/step_costs.hpp"
#include "engine/io/h5.hpp"

using namespace densus;
using namespace densus::campaign;
namespace fs = std::filesystem;

namespace {
/// A result file as densus_run writes it, as far as the costs read it.
void write_result(const fs::path& path, double ns, double I_over_J, int lubrication,
                  bool complete = true) {
  H5Writer h5(path.string());
  h5.attr("/", "complete", static_cast<std::int64_t>(complete ? 1 : 0));
  h5.attr("/run", "particle_steps_per_second", 1e9 / ns);
  h5.attr("/parameters", "I_over_J", std::to_string(I_over_J));
  h5.attr("/parameters", "lubrication", std::to_string(lubrication));
  h5.commit();
}
}  // namespace

TEST(StepCosts, MediansOfEachKindFromCompleteResultsOnly) {
  const fs::path dir = fs::temp_directory_path() / "densus_test_step_costs";
  fs::remove_all(dir);
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  // wet: 4 runs over two directories, median (14 + 16)/2
  write_result(dir / "a" / "w1.h5", 12.0, 10.0, 0);
  write_result(dir / "a" / "w2.h5", 14.0, 100.0, 0);
  write_result(dir / "b" / "w3.h5", 16.0, 0.1, 0);
  write_result(dir / "b" / "w4.h5", 40.0, 1000.0, 0);
  // not results: an incomplete run, a final state and a checkpoint of the same kind
  write_result(dir / "a" / "w5.h5", 1000.0, 10.0, 0, false);
  write_result(dir / "a" / "w1.state.h5", 1000.0, 10.0, 0);
  write_result(dir / "a" / "w6.ckpt.h5", 1000.0, 10.0, 0);
  // lubricated: 3 runs, median 120
  write_result(dir / "b" / "l1.h5", 150.0, 10.0, 1);
  write_result(dir / "b" / "l2.h5", 120.0, 10.0, 1);
  write_result(dir / "b" / "l3.h5", 100.0, 10.0, 1);
  // dry: 2 runs, fewer than 3: the default stays
  write_result(dir / "a" / "d1.h5", 7.0, 0.0, 0);
  write_result(dir / "a" / "d2.h5", 8.0, 0.0, 0);

  const StepCosts costs = measured_step_costs(
      {(dir / "a").string(), (dir / "b").string(), (dir / "missing").string()});
  const StepCosts defaults;
  EXPECT_EQ(costs.ns[StepCosts::wet], 15.0);
  EXPECT_EQ(costs.runs[StepCosts::wet], 4);
  EXPECT_EQ(costs.ns[StepCosts::lubricated], 120.0);
  EXPECT_EQ(costs.runs[StepCosts::lubricated], 3);
  EXPECT_EQ(costs.ns[StepCosts::dry], defaults.ns[StepCosts::dry]);
  EXPECT_EQ(costs.runs[StepCosts::dry], 0);
  EXPECT_NE(costs.describe().find("median of 4 runs"), std::string::npos) << costs.describe();

  // A run's estimate scales with its kind's cost.
  RunParams wet;
  wet.I_over_J = 10.0;
  EXPECT_DOUBLE_EQ(estimated_seconds(wet, costs) / estimated_seconds(wet),
                   15.0 / defaults.ns[StepCosts::wet]);
  fs::remove_all(dir);
}

namespace {
/// A finished wet run with error targets that took `share` of its cap of 20 strains plus 0.5
/// of dilation (shear rate I, dt 0.001: 1000/I steps a strain).
void write_stopped(const fs::path& path, double I, double share, double targets = 0.005,
                   double I_over_J = 10.0) {
  H5Writer h5(path.string());
  h5.attr("/", "complete", std::int64_t{1});
  h5.attr("/run", "particle_steps_per_second", 1e8);
  h5.attr("/parameters", "I_over_J", std::to_string(I_over_J));
  h5.attr("/parameters", "lubrication", std::string("0"));
  h5.attr("/parameters", "inertial_number", std::to_string(I));
  h5.attr("/parameters", "strain", std::string("20"));
  h5.attr("/parameters", "dilation_strain", std::string("0.5"));
  h5.attr("/parameters", "target_mu_err", std::to_string(targets));
  h5.attr("/parameters", "target_phi_err", std::to_string(targets));
  h5.attr("/resolved", "shear_rate", I);
  h5.attr("/resolved", "dt", 0.001);
  const double per_strain = 1000.0 / I, dilation = 0.5 * per_strain;
  // taken = steps + dilation = share x (20 per_strain + dilation)
  h5.attr("/run", "steps",
          static_cast<std::int64_t>(std::llround(share * (20.0 * per_strain + dilation) -
                                                 dilation)));
  h5.commit();
}
}  // namespace

TEST(StepCosts, RunsWithErrorTargetsAreEstimatedAtTheShareOfTheCapTakenNearTheirI) {
  const fs::path dir = fs::temp_directory_path() / "densus_test_cap_share";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // Near I = 10^-3: three runs (median 0.3); near 10^-1: two (too few); one without targets.
  write_stopped(dir / "a.h5", 1e-3, 0.2);
  write_stopped(dir / "b.h5", 1e-3, 0.3);
  write_stopped(dir / "c.h5", 1.5e-3, 0.5);  // log10 distance 0.18: near 10^-3
  write_stopped(dir / "d.h5", 0.1, 0.9);
  write_stopped(dir / "e.h5", 0.1, 0.8);
  write_stopped(dir / "f.h5", 1e-3, 0.01, 0.0);  // no targets: ran to its cap, not a share
  const StepCosts costs = measured_step_costs({dir.string()});
  ASSERT_EQ(costs.stopped.size(), 5u);
  RunParams p;
  p.I_over_J = 10.0;
  p.target_mu_err = 0.005;
  p.inertial_number = 1e-3;
  EXPECT_NEAR(costs.cap_share(p), 0.3, 1e-6);
  p.inertial_number = 10.0 * 1e-3;  // a decade away: no runs near it
  EXPECT_EQ(costs.cap_share(p), 1.0);
  p.inertial_number = 0.1;  // two runs only
  EXPECT_EQ(costs.cap_share(p), 1.0);
  p.inertial_number = 1e-3;
  p.target_mu_err = p.target_phi_err = 0.0;  // runs to its cap
  EXPECT_EQ(costs.cap_share(p), 1.0);
  // The estimate follows the share.
  RunParams stopping = p;
  stopping.target_phi_err = 0.001;
  EXPECT_NEAR(estimated_seconds(stopping, costs) / estimated_seconds(p, costs), 0.3, 1e-6);
  EXPECT_NE(costs.describe().find("5 such runs"), std::string::npos) << costs.describe();

  // The viscous side (I/J <= 1): its own median once it has 3 runs near the I, else all.
  write_stopped(dir / "v1.h5", 1e-3, 0.9, 0.005, 0.1);
  write_stopped(dir / "v2.h5", 1e-3, 1.0, 0.005, 1.0);
  RunParams viscous = stopping;
  viscous.I_over_J = 0.1;
  EXPECT_NEAR(measured_step_costs({dir.string()}).cap_share(viscous), 0.5, 1e-6);  // all five
  write_stopped(dir / "v3.h5", 1.2e-3, 0.8, 0.005, 1.0);
  const StepCosts with_side = measured_step_costs({dir.string()});
  EXPECT_NEAR(with_side.cap_share(viscous), 0.9, 1e-6);
  EXPECT_NEAR(with_side.cap_share(stopping), 0.3, 1e-6);  // the inertial side keeps its own
  fs::remove_all(dir);
}
