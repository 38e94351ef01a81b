// Unit tests of the analysis stage on synthetic data made from known constants plus Gaussian
// noise with stated errors (fixed seeds). The constants are our own choice, not the paper's.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>

#include "analysis/collapse.hpp"
#include "analysis/curves.hpp"
#include "analysis/dissipation_fit.hpp"
#include "analysis/divergence_fit.hpp"
#include "analysis/flow_points.hpp"
#include "analysis/global_fit.hpp"
#include "analysis/mu_of_phi_fit.hpp"
#include "analysis/results_tables.hpp"
#include "analysis/rheology.hpp"
#include "analysis/table.hpp"
#include "engine/io/h5.hpp"
#include "engine/rng.hpp"

namespace da = densus::analysis;

namespace {

const da::RheologyConstants truth{0.8, 0.80, 0.35, 0.30, 0.9, 0.25};
const std::vector<double> families_I_over_J = {1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3};

/// Standard normal deviate by Box-Muller from the engine's seeded stream.
double gaussian(densus::Rng& rng) {
  const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

/// phi and mu of a point of family f at (I, J), without noise.
using Law = std::function<std::pair<double, double>(std::size_t f, double I, double J)>;

Law collapsing_law(const da::RheologyConstants& c) {
  return [c](std::size_t, double I, double J) {
    const double K = da::K_number(c.alpha, I, J);
    return std::pair{da::phi_of_K(c, K), da::mu_of_K(c, K)};
  };
}

/// No collapse: each family has its own alpha and its own phi_c, so phi and mu depend on I and
/// J separately and differently per family.
Law non_collapsing_law(const da::RheologyConstants& c) {
  return [c](std::size_t f, double I, double J) {
    da::RheologyConstants cf = c;
    cf.alpha = c.alpha * std::pow(4.0, static_cast<double>(f) - 2.5);
    cf.phi_c = c.phi_c + 0.004 * (f % 2 ? 1.0 : -1.0);
    const double K = da::K_number(cf.alpha, I, J);
    return std::pair{da::phi_of_K(cf, K), da::mu_of_K(cf, K)};
  };
}

/// Families of I/J from 1e-2 to 1e3, I from 10^-3.5 to 10^-0.5 in steps of 1/8 decade, kept
/// where K <= 0.25 (phi stays in the dense range). Errors grow with K as in sheared runs; the
/// noise is `noise_factor` times the stated errors.
da::FlowPoints make_points(const Law& law, std::uint64_t seed, double alpha_for_range = 0.8,
                           double noise_factor = 1.0) {
  densus::Rng rng(seed);
  da::FlowPoints p;
  for (std::size_t f = 0; f < families_I_over_J.size(); ++f) {
    for (int step = 0; step <= 24; ++step) {
      const double I = std::pow(10.0, -3.5 + step / 8.0);
      const double J = I / families_I_over_J[f];
      const double K = da::K_number(alpha_for_range, I, J);
      if (K > 0.25) continue;
      const auto [phi, mu] = law(f, I, J);
      const double phi_err = 0.0008 + 0.002 * std::sqrt(K);
      const double mu_err = 0.004 + 0.01 * std::sqrt(K);
      p.I_over_J.push_back(families_I_over_J[f]);
      p.I.push_back(I);
      p.J.push_back(J);
      p.phi.push_back(phi + noise_factor * phi_err * gaussian(rng));
      p.phi_err.push_back(phi_err);
      p.mu.push_back(mu + noise_factor * mu_err * gaussian(rng));
      p.mu_err.push_back(mu_err);
    }
  }
  return p;
}

double truth_of(const std::string& name) {
  if (name == "alpha") return truth.alpha;
  if (name == "phi_c") return truth.phi_c;
  if (name == "b") return truth.b;
  if (name == "mu_c") return truth.mu_c;
  if (name == "mu_F") return truth.mu_F;
  return truth.sqrt_K0;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

da::Table parse(const std::string& text) {
  std::istringstream in(text);
  return da::Table::parse(in, "points.tsv");
}

}  // namespace

// ---------------------------------------------------------------- global fit, Eqs. 6-7

TEST(GlobalFit, RecoversKnownConstantsWithinThreeStandardErrors) {
  const da::FlowPoints p = make_points(collapsing_law(truth), 1);
  const da::MasterCurveFit g = da::fit_master_curves(p);
  EXPECT_TRUE(g.fit.converged);
  for (const auto& name : da::rheology_constant_names()) {
    const double value = g.fit.value(name), err = g.fit.stderr_of(name);
    EXPECT_GT(err, 0.0) << name;
    EXPECT_LT(std::abs(value - truth_of(name)), 3.0 * err)
        << name << " = " << value << " +- " << err << ", truth " << truth_of(name);
  }
  EXPECT_NEAR(g.fit.chi2_red, 1.0, 4.0 * std::sqrt(2.0 / static_cast<double>(g.fit.dof)));
}

/// rms over seeds and the six constants of (fit - truth)/stderr.
double pull_rms(std::uint64_t first_seed, int realisations, double noise_factor) {
  double sum_sq = 0.0;
  std::size_t count = 0;
  for (std::uint64_t seed = first_seed; seed < first_seed + realisations; ++seed) {
    const da::MasterCurveFit g =
        da::fit_master_curves(make_points(collapsing_law(truth), seed, 0.8, noise_factor));
    for (const auto& name : da::rheology_constant_names()) {
      const double pull = (g.fit.value(name) - truth_of(name)) / g.fit.stderr_of(name);
      sum_sq += pull * pull;
      ++count;
    }
  }
  return std::sqrt(sum_sq / static_cast<double>(count));
}

TEST(GlobalFit, StandardErrorsMatchTheScatterOverNoiseRealisations) {
  const double rms = pull_rms(100, 20, 1.0);
  EXPECT_GT(rms, 0.6);
  EXPECT_LT(rms, 1.6);
}

TEST(GlobalFit, UnderstatedErrorsAreInflatedByTheReducedChi2) {
  // Noise twice the stated errors: chi2_red ~ 4 and the covariance scaled by it keeps the
  // pulls near 1 (unscaled, they would be near 2).
  const double rms = pull_rms(200, 10, 2.0);
  EXPECT_GT(rms, 0.6);
  EXPECT_LT(rms, 1.6);
}

TEST(GlobalFit, StartingValuesComeFromTheDataForOtherConstants) {
  // A quite different rheology must be found from the same starting-value strategy.
  const da::RheologyConstants other{3.0, 0.70, 0.6, 0.10, 0.5, 0.05};
  const da::MasterCurveFit g = da::fit_master_curves(make_points(collapsing_law(other), 7, 3.0));
  EXPECT_LT(std::abs(g.constants.alpha - other.alpha), 3.0 * g.fit.stderr_of("alpha"));
  EXPECT_LT(std::abs(g.constants.phi_c - other.phi_c), 3.0 * g.fit.stderr_of("phi_c"));
  EXPECT_LT(std::abs(g.constants.sqrt_K0 - other.sqrt_K0), 3.0 * g.fit.stderr_of("sqrt_K0"));
}

// ---------------------------------------------------------------- fitted range of K

/// The truth up to K_bend; beyond it the viscous families (I/J <= 1) bend below b sqrt(K), as
/// Boyer's phi_c/(1 + sqrt J) does, while the inertial ones keep the law.
Law bending_viscous_law(const da::RheologyConstants& c, double K_bend) {
  return [c, K_bend](std::size_t f, double I, double J) {
    const double K = da::K_number(c.alpha, I, J);
    double phi = da::phi_of_K(c, K);
    if (families_I_over_J[f] <= 1.0 && K > K_bend) phi -= 0.5 * (K - K_bend);
    return std::pair{phi, da::mu_of_K(c, K)};
  };
}

TEST(KRange, FittedRangeRecoversTheLawWhereItHolds) {
  const double K_bend = 0.02;
  const da::FlowPoints all = make_points(bending_viscous_law(truth, K_bend), 21);
  // Over every point the bend biases the fit and breaks the collapse.
  const da::MasterCurveFit wide = da::fit_master_curves(all);
  EXPECT_GT(wide.fit.chi2_red, 3.0);
  // Restricted to K <= K_bend, with the range's own alpha, the truth is recovered.
  da::FlowPoints p = all;
  const std::vector<std::string> messages = da::keep_fitted_K_range(p, K_bend);
  ASSERT_FALSE(messages.empty());
  EXPECT_NE(messages.back().find("settled"), std::string::npos) << messages.back();
  EXPECT_EQ(messages.size() - 1, all.size() - p.size());  // one message per point left out
  EXPECT_LT(p.size(), all.size());
  const da::MasterCurveFit g = da::fit_master_curves(p);
  for (const auto& name : da::rheology_constant_names())
    EXPECT_LT(std::abs(g.fit.value(name) - truth_of(name)), 3.0 * g.fit.stderr_of(name))
        << name << " = " << g.fit.value(name) << " +- " << g.fit.stderr_of(name);
  EXPECT_LT(g.fit.chi2_red, 2.0);
  std::printf("all %zu points: alpha %.3f, chi2_red %.1f; K <= %g: %zu points, alpha %.3f +- "
              "%.3f (truth %.3f), chi2_red %.2f\n",
              all.size(), wide.constants.alpha, wide.fit.chi2_red, K_bend, p.size(),
              g.constants.alpha, g.fit.stderr_of("alpha"), truth.alpha, g.fit.chi2_red);
  // The range is self-consistent: every point kept has K <= K_bend with the fitted alpha, and
  // every point left out has K > K_bend.
  const std::vector<bool> beyond = da::beyond_K(all, g.constants.alpha, K_bend);
  EXPECT_EQ(static_cast<std::size_t>(std::count(beyond.begin(), beyond.end(), false)), p.size());
  EXPECT_TRUE(da::test_collapse(p, g).pass);
}

// ---------------------------------------------------------------- collapse test

TEST(Collapse, PassesForCollapsingData) {
  const da::FlowPoints p = make_points(collapsing_law(truth), 2);
  const da::CollapseReport r = da::test_collapse(p, da::fit_master_curves(p));
  EXPECT_TRUE(r.pass) << r.verdict;
  EXPECT_LT(r.chi2_red_K, 0.1 * r.chi2_red_J);
  EXPECT_LT(r.chi2_red_K, 0.1 * r.chi2_red_I);
  EXPECT_GT(r.spread_dof, 10u);
  EXPECT_EQ(r.families.size(), families_I_over_J.size());
  // Each law alone finds the alpha they share.
  EXPECT_LT(std::abs(r.alpha_phi - truth.alpha), 3.0 * r.alpha_phi_err) << r.alpha_phi;
  EXPECT_LT(std::abs(r.alpha_mu - truth.alpha), 3.0 * r.alpha_mu_err) << r.alpha_mu;
  EXPECT_TRUE(r.diagnostic_notes.empty()) << r.diagnostic_notes;
  // One alpha in tau and in P.
  EXPECT_LT(std::abs(r.alpha_ratio - 1.0), 3.0 * r.alpha_ratio_err) << r.alpha_ratio;
}

TEST(Collapse, TwoAlphasRecoverTheirRatio) {
  // tau^p with alpha_tau = 1.3 alpha_P: mu(K_P) times (J + alpha_tau I^2)/(J + alpha_P I^2).
  const double ratio = 1.3;
  const Law law = [ratio](std::size_t, double I, double J) {
    const double K_P = da::K_number(truth.alpha, I, J);
    const double K_tau = da::K_number(ratio * truth.alpha, I, J);
    return std::pair{da::phi_of_K(truth, K_P), da::mu_of_K(truth, K_P) * K_tau / K_P};
  };
  const da::FlowPoints p = make_points(law, 6);
  const da::CollapseReport r = da::test_collapse(p, da::fit_master_curves(p));
  EXPECT_LT(std::abs(r.alpha_ratio - ratio), 3.0 * r.alpha_ratio_err)
      << r.alpha_ratio << " +- " << r.alpha_ratio_err;
  EXPECT_LT(r.alpha_ratio_err, 0.1);
  EXPECT_LT(std::abs(r.alpha_P - truth.alpha), 3.0 * r.alpha_P_err) << r.alpha_P;
  EXPECT_LT(r.chi2_red_two_alphas, 1.5);
}

TEST(Collapse, EachLawAloneFindsItsOwnAlpha) {
  // phi collapses with alpha = 0.8, mu with alpha = 1.6: one shared alpha cannot do both.
  const Law two_alphas = [](std::size_t, double I, double J) {
    da::RheologyConstants c = truth;
    const double phi = da::phi_of_K(c, da::K_number(c.alpha, I, J));
    c.alpha = 2.0 * truth.alpha;
    return std::pair{phi, da::mu_of_K(c, da::K_number(c.alpha, I, J))};
  };
  const da::FlowPoints p = make_points(two_alphas, 5);
  const da::CollapseReport r = da::test_collapse(p, da::fit_master_curves(p));
  EXPECT_LT(std::abs(r.alpha_phi - truth.alpha), 3.0 * r.alpha_phi_err) << r.alpha_phi;
  EXPECT_LT(std::abs(r.alpha_mu - 2.0 * truth.alpha), 3.0 * r.alpha_mu_err) << r.alpha_mu;
  EXPECT_LT(r.chi2_red_phi, 1.5);
  EXPECT_LT(r.chi2_red_mu, 1.5);
  EXPECT_FALSE(r.pass) << r.verdict;
}

TEST(Collapse, FailsForDataWithoutCollapse) {
  const da::FlowPoints p = make_points(non_collapsing_law(truth), 3);
  const da::CollapseReport r = da::test_collapse(p, da::fit_master_curves(p));
  EXPECT_FALSE(r.pass) << r.verdict;
  EXPECT_GT(r.spread_chi2_red, r.criterion.max_spread_chi2_red) << r.verdict;
}

TEST(Collapse, FailsForSmallFamilyOffsets) {
  // Families whose phi_c differ by +-0.002 (a few phi errors) at the same alpha.
  const Law offsets = [](std::size_t f, double I, double J) {
    da::RheologyConstants c = truth;
    c.phi_c += f % 2 ? 0.002 : -0.002;
    const double K = da::K_number(c.alpha, I, J);
    return std::pair{da::phi_of_K(c, K), da::mu_of_K(c, K)};
  };
  const da::FlowPoints p = make_points(offsets, 14);
  const da::CollapseReport r = da::test_collapse(p, da::fit_master_curves(p));
  EXPECT_FALSE(r.pass) << r.verdict;
  EXPECT_GT(r.spread_chi2_red, r.criterion.max_spread_chi2_red) << r.verdict;
  // Each family's offset, in the units of phi: +-0.002 about the shared fit (whose phi_c is
  // their mean, three families of each sign), and none in mu, which phi_c does not enter.
  ASSERT_EQ(r.families.size(), families_I_over_J.size());
  for (std::size_t f = 0; f < r.families.size(); ++f) {
    EXPECT_NEAR(r.families[f].offset_phi, f % 2 ? 0.002 : -0.002, 0.0005) << "family " << f;
    EXPECT_NEAR(r.families[f].offset_mu, 0.0, 0.002) << "family " << f;
  }
}

// ---------------------------------------------------------------- Eq. 8, Fig. 3c, Fig. 1

TEST(MuOfPhi, DirectFitAgreesWithTheConstants) {
  // phi_c is held at the global fit's value: Eq. 8 alone determines only 3 of its 4 constants.
  const da::FlowPoints p = make_points(collapsing_law(truth), 4);
  const da::MasterCurveFit g = da::fit_master_curves(p);
  const da::MuOfPhiFit d = da::fit_mu_of_phi(p, g.constants);
  const auto within = [&](const char* name, double expected) {
    EXPECT_LT(std::abs(d.fit.value(name) - expected), 3.0 * d.fit.stderr_of(name))
        << name << " = " << d.fit.value(name) << " +- " << d.fit.stderr_of(name);
  };
  within("mu_c", truth.mu_c);
  within("mu_F", truth.mu_F);
  within("b_sqrt_K0", truth.b * truth.sqrt_K0);
  EXPECT_LT(d.fit.chi2_red, 1.5);
}

TEST(Divergence, FpDivergesWithExponentTwoAndPrefactorBSquared) {
  const da::FlowPoints p = make_points(collapsing_law(truth), 5);
  const da::MasterCurveFit g = da::fit_master_curves(p);
  const da::DivergenceFit f =
      da::fit_divergence(p, g.constants.alpha, da::StressFunction::f_p, g.constants.phi_c, false);
  // Eq. 6 gives f_p = 1/K = b^2 (phi_c - phi)^-2.
  EXPECT_LT(std::abs(f.n - 2.0), 3.0 * f.n_err) << f.n << " +- " << f.n_err;
  EXPECT_LT(std::abs(f.A - truth.b * truth.b), 3.0 * f.A_err) << f.A << " +- " << f.A_err;
  const da::DivergenceFit free =
      da::fit_divergence(p, g.constants.alpha, da::StressFunction::f_p, g.constants.phi_c, true);
  EXPECT_LT(std::abs(free.phi_c - truth.phi_c), 3.0 * free.phi_c_err);
  EXPECT_LT(std::abs(free.n - 2.0), 3.0 * free.n_err);
}

TEST(Divergence, FtauDivergesMoreSlowlyAwayFromJamming) {
  // f_tau = mu(K)/K: mu grows with K, so the effective exponent over the range is below 2.
  const da::FlowPoints p = make_points(collapsing_law(truth), 6);
  const da::MasterCurveFit g = da::fit_master_curves(p);
  const da::DivergenceFit f =
      da::fit_divergence(p, g.constants.alpha, da::StressFunction::f_tau, g.constants.phi_c, false);
  EXPECT_GT(f.n, 1.0);
  EXPECT_LT(f.n, 2.0);
}

// f_tau's fit reweights its points by the effective variance of the last pass; once that has
// converged, the next pass starts at its own minimum and no step can lower chi2 (GSL: "no
// progress"). That is the fixed point reached, not a failed fit (it once stopped densus_fit on
// the 1000-grain data of campaigns/VISCOUS_BRANCH.md).
TEST(Divergence, FtauConvergesOnEveryNoiseRealisation) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const da::FlowPoints p = make_points(collapsing_law(truth), seed);
    const da::MasterCurveFit g = da::fit_master_curves(p);
    EXPECT_NO_THROW(da::fit_divergence(p, g.constants.alpha, da::StressFunction::f_tau,
                                       g.constants.phi_c, false))
        << "seed " << seed;
  }
}

TEST(Dissipation, FractionFitRecoversCoefficientAndAlpha) {
  // Points at fixed phi (K = K_star) over I/J from 1e-2 to 1e3: alpha I^2 + I/(I/J) = K_star.
  const double K_star = 0.01, c = 0.7;
  densus::Rng rng(8);
  std::vector<double> I, J, frac, err;
  for (int k = 0; k <= 20; ++k) {
    const double r = std::pow(10.0, -2.0 + 0.25 * k);
    const double i =
        (-1.0 / r + std::sqrt(1.0 / (r * r) + 4.0 * truth.alpha * K_star)) / (2.0 * truth.alpha);
    I.push_back(i);
    J.push_back(i / r);
    err.push_back(0.01);
    frac.push_back(c * da::viscous_share(truth.alpha, i, i / r) + 0.01 * gaussian(rng));
  }
  const auto fixed = da::fit_dissipation_fraction("Gamma_dA", I, J, frac, err, truth.alpha, false);
  EXPECT_LT(std::abs(fixed.c - c), 3.0 * fixed.c_err);
  const auto free = da::fit_dissipation_fraction("Gamma_dA", I, J, frac, err, 0.0, true);
  EXPECT_LT(std::abs(free.c - c), 3.0 * free.c_err);
  EXPECT_LT(std::abs(free.alpha - truth.alpha), 3.0 * free.alpha_err);
}

// ---------------------------------------------------------------- robustness

TEST(Robustness, TooFewPointsIsAnError) {
  da::FlowPoints p = make_points(collapsing_law(truth), 9);
  for (auto* v : {&p.I_over_J, &p.I, &p.J, &p.phi, &p.phi_err, &p.mu, &p.mu_err}) v->resize(3);
  const std::string msg = message_of([&] { da::fit_master_curves(p); });
  EXPECT_NE(msg.find("too few points"), std::string::npos) << msg;
}

TEST(Robustness, NonFiniteInputIsAnError) {
  da::FlowPoints p = make_points(collapsing_law(truth), 10);
  p.mu[5] = std::nan("");
  const std::string msg = message_of([&] { da::fit_master_curves(p); });
  EXPECT_NE(msg.find("point 5: mu is not finite"), std::string::npos) << msg;
  p.mu[5] = 0.5;
  p.phi_err[2] = 0.0;
  EXPECT_NE(message_of([&] { da::fit_master_curves(p); }).find("phi_err"), std::string::npos);
}

TEST(Robustness, NonConvergenceIsAnError) {
  da::NllsOptions one_step;
  one_step.max_iterations = 1;
  const da::FlowPoints p = make_points(collapsing_law(truth), 11);
  const std::string msg = message_of([&] { da::fit_master_curves(p, da::Scaling::K, one_step); });
  EXPECT_NE(msg.find("did not converge"), std::string::npos) << msg;
}

TEST(Robustness, UndeterminedParameterIsAnError) {
  // All points at one Stokes number: c and alpha of Fig. 1's law cannot be told apart.
  const std::vector<double> I = {0.01, 0.02, 0.04, 0.08}, J = {0.001, 0.004, 0.016, 0.064};
  const std::vector<double> f = {0.5, 0.51, 0.49, 0.5}, e = {0.01, 0.01, 0.01, 0.01};
  const std::string msg =
      message_of([&] { da::fit_dissipation_fraction("Gamma_dA", I, J, f, e, 0.0, true); });
  EXPECT_NE(msg.find("not determined"), std::string::npos) << msg;
}

// ---------------------------------------------------------------- TSV tables

TEST(Table, ReadsNamedColumnsAndSkipsComments) {
  const da::Table t =
      parse("# written by a test\nI\tJ\tfamily\n\n0.1\t1e-3\ta\n# note\n+2\t-3\tb\n");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.numeric_column("J"), (std::vector<double>{1e-3, -3.0}));
  EXPECT_EQ(t.cell(1, "family"), "b");
  EXPECT_EQ(t.line_of_row(1), 6u);
}

TEST(Table, ErrorsNameFileLineAndColumn) {
  const std::string header = "I_over_J\tI\tJ\tphi\tphi_err\tmu\tmu_err\n";
  const std::string row = "1\t0.01\t0.01\t0.7\t0.001\t0.4\t0.01\n";
  EXPECT_NE(message_of([&] {
              parse(header + row + "1\t0.02\t0.02\tabc\t0.001\t0.4\t0.01\n").numeric_column("phi");
            }).find("points.tsv:3: column 'phi' (field 4): 'abc' is not a number"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              parse(header + row + "1\t0.02\t0.02\t0.7\t0.001\tnan\t0.01\n").numeric_column("mu");
            }).find("points.tsv:3: column 'mu' (field 6): 'nan' is not finite"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              parse(header + row + "1\t0.02\n");
            }).find("points.tsv:3: 2 fields, but the header (line 1) has 7 columns"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              parse("I\tJ\n1\t2\n").numeric_column("mu_err");
            }).find("points.tsv:1: missing column 'mu_err'"),
            std::string::npos);
  EXPECT_NE(message_of([&] { parse("I J\n1 2\n"); }).find("no tab"), std::string::npos);
}

TEST(Table, PointsFileRoundTripAndSignChecks) {
  const auto dir = std::filesystem::temp_directory_path() / "densus_test_fits";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "points.tsv").string();
  const da::FlowPoints p = make_points(collapsing_law(truth), 12);
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < p.size(); ++k)
    rows.push_back({da::format_number(p.I_over_J[k]), da::format_number(p.I[k]),
                    da::format_number(p.J[k]), "0.123", da::format_number(p.phi[k]),
                    da::format_number(p.phi_err[k]), da::format_number(p.mu[k]),
                    da::format_number(p.mu_err[k])});
  da::write_table(path, {"synthetic"},
                  {"I_over_J", "I", "J", "K", "phi", "phi_err", "mu", "mu_err"}, rows);
  const da::FlowPoints q = da::read_flow_points(path);
  EXPECT_EQ(q.phi, p.phi);  // shortest round-trip formatting is exact
  EXPECT_EQ(q.J, p.J);

  rows[4][5] = "-0.001";  // phi_err of the 5th row, file line 2 + 5 = 7
  da::write_table(path, {"synthetic"},
                  {"I_over_J", "I", "J", "K", "phi", "phi_err", "mu", "mu_err"}, rows);
  const std::string msg = message_of([&] { da::read_flow_points(path); });
  EXPECT_NE(msg.find("points.tsv:7: column 'phi_err'"), std::string::npos) << msg;
  std::filesystem::remove_all(dir);
}

TEST(Table, PointsOutOfPressureBalanceAreLeftOutWithTheirLine) {
  const auto dir = std::filesystem::temp_directory_path() / "densus_test_balance";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "points.tsv").string();
  const da::FlowPoints p = make_points(collapsing_law(truth), 14);
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < p.size(); ++k)
    rows.push_back({da::format_number(p.I_over_J[k]), da::format_number(p.I[k]),
                    da::format_number(p.J[k]), da::format_number(p.phi[k]),
                    da::format_number(p.phi_err[k]), da::format_number(p.mu[k]),
                    da::format_number(p.mu_err[k]), "1.05", "1"});
  rows[2][7] = "1.2";   // band 20 % above the wall's load: file line 2 + 3 = 5
  rows[6][7] = "0.85";  // 15 % below: line 9
  da::write_table(path, {"synthetic"},
                  {"I_over_J", "I", "J", "phi", "phi_err", "mu", "mu_err", "pressure",
                   "wall_pressure"},
                  rows);
  da::FlowPoints kept = da::read_flow_points(path);
  const auto reported = da::unbalanced_points(kept, da::kPressureImbalance, true);
  EXPECT_EQ(kept.size(), p.size());
  ASSERT_EQ(reported.size(), 2u);
  EXPECT_NE(reported[0].find("points.tsv:5: the band's P^p = 1.2"), std::string::npos)
      << reported[0];
  EXPECT_NE(reported[1].find("points.tsv:9:"), std::string::npos) << reported[1];

  da::FlowPoints q = da::read_flow_points(path);
  EXPECT_EQ(da::unbalanced_points(q, da::kPressureImbalance, false).size(), 2u);
  ASSERT_EQ(q.size(), p.size() - 2);
  EXPECT_EQ(q.phi[2], p.phi[3]);  // the rows after a dropped one move up, in order
  EXPECT_EQ(q.mu_err[5], p.mu_err[7]);
  EXPECT_EQ(q.line[5], 2u + 8u);
  EXPECT_NO_THROW(da::check_flow_points(q, "filtered"));
  // A looser bound keeps the 15 % point; a table without the columns has nothing to report.
  da::FlowPoints r = da::read_flow_points(path);
  EXPECT_EQ(da::unbalanced_points(r, 0.16, false).size(), 1u);
  da::FlowPoints none = p;
  EXPECT_TRUE(da::unbalanced_points(none, 0.1, false).empty());
  EXPECT_EQ(none.size(), p.size());
  std::filesystem::remove_all(dir);
}

// Replicates of one point merge into their mean; the error is the larger of the block and the
// seed-scatter estimates; rows of other points (I/J, imposed I or n_grains) stay apart.
TEST(Replicates, SeedsOfOnePointMergeIntoTheirMean) {
  da::FlowPoints p;
  p.source = "t.tsv";
  auto row = [&](double IJ, double I0, double N, double phi, double err, double mu, double line) {
    p.I_over_J.push_back(IJ);
    p.imposed_I.push_back(I0);
    p.n_grains.push_back(N);
    p.I.push_back(I0 * 1.1);
    p.J.push_back(I0 * 1.1 / IJ);
    p.phi.push_back(phi);
    p.phi_err.push_back(err);
    p.mu.push_back(mu);
    p.mu_err.push_back(0.1);  // block errors dominate mu
    p.line.push_back(static_cast<std::size_t>(line));
  };
  row(10, 0.01, 200, 0.70, 0.001, 0.40, 3);
  row(10, 0.03, 200, 0.80, 0.001, 0.50, 4);  // another I
  row(10, 0.01, 200, 0.72, 0.001, 0.42, 5);
  row(100, 0.01, 200, 0.90, 0.001, 0.60, 6);  // another I/J
  row(10, 0.01, 200, 0.74, 0.001, 0.44, 7);
  row(10, 0.01, 500, 0.75, 0.001, 0.45, 8);  // another size
  const da::FlowPoints p0 = p;
  const auto messages = da::merge_replicates(p);
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find("t.tsv:3,5,7: 3 replicates"), std::string::npos) << messages[0];
  ASSERT_EQ(p.size(), 4u);
  EXPECT_NO_THROW(da::check_flow_points(p, "merged"));
  EXPECT_NEAR(p.phi[0], 0.72, 1e-15);
  EXPECT_NEAR(p.phi_err[0], 0.02 / std::sqrt(3.0), 1e-15);  // scatter: s = 0.02, n = 3
  EXPECT_NEAR(p.mu[0], 0.42, 1e-15);
  EXPECT_NEAR(p.mu_err[0], 0.1 / std::sqrt(3.0), 1e-15);  // block: sqrt(3 x 0.1^2) / 3
  EXPECT_NEAR(p.I[0], 0.011, 1e-15);
  EXPECT_EQ(p.line[0], 3u);
  EXPECT_EQ(p.phi[1], 0.80);
  EXPECT_EQ(p.phi[2], 0.90);
  EXPECT_EQ(p.phi[3], 0.75);
  // The balance test reads the merged point's mean band pressure and names all its lines.
  da::FlowPoints b;
  b.source = "b.tsv";
  for (int k = 0; k < 4; ++k) {
    const bool other = k == 3;
    b.I_over_J.push_back(10);
    b.imposed_I.push_back(other ? 0.03 : 0.01);
    b.I.push_back(0.01);
    b.J.push_back(0.001);
    b.phi.push_back(0.8);
    b.phi_err.push_back(0.001);
    b.mu.push_back(0.3);
    b.mu_err.push_back(0.01);
    b.line.push_back(static_cast<std::size_t>(3 + k));
    b.pressure.push_back(std::array{1.25, 0.8, 0.95, 0.85}[k]);  // seeds: mean 1.0
    b.wall_pressure.push_back(1.0);
  }
  da::merge_replicates(b);
  const auto unbalanced = da::unbalanced_points(b, da::kPressureImbalance, false);
  ASSERT_EQ(unbalanced.size(), 1u);
  EXPECT_NE(unbalanced[0].find("b.tsv:6: the band's P^p = 0.85"), std::string::npos)
      << unbalanced[0];
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b.merged_lines[0], "3,4,5");
  // With densus_export's replicate_of key, rows of one I/J and imposed I but another
  // parameter (e.g. the restitution) stay apart, and the key alone groups the seeds.
  da::FlowPoints k = p0;
  k.replicate_of = {"e05", "e05", "e09", "e09", "e05", "e05"};
  k.imposed_I.clear();
  const auto keyed = da::merge_replicates(k);
  ASSERT_EQ(keyed.size(), 2u);
  EXPECT_NE(keyed[0].find("t.tsv:3,4,7,8: 4 replicates of I/J = 10 merged"), std::string::npos)
      << keyed[0];
  EXPECT_NE(keyed[1].find("t.tsv:5,6: 2 replicates"), std::string::npos) << keyed[1];
  ASSERT_EQ(k.size(), 2u);
  EXPECT_EQ(k.replicate_of, (std::vector<std::string>{"e05", "e09"}));
  EXPECT_NEAR(k.phi[1], 0.81, 1e-15);
  // Without the imposed I or a key a table has no replicates to merge.
  da::FlowPoints q = make_points(collapsing_law(truth), 6);
  const std::size_t n = q.size();
  EXPECT_TRUE(da::merge_replicates(q).empty());
  EXPECT_EQ(q.size(), n);
}

// The point of merging: replicates whose block errors are 5x too small (slow fluctuations the
// blocks miss). The merged error covers the truth about as often as a 1-sigma interval of a
// t distribution with 3 degrees of freedom (61 %); the block error alone would (17 %).
TEST(Replicates, MergedErrorCoversTheTruthWhenBlockErrorsAreTooSmall) {
  densus::Rng rng(11);
  const double truth_phi = 0.75, sigma = 0.01, reported = 0.002;
  const int groups = 2000, seeds = 4;
  da::FlowPoints p;
  for (int g = 0; g < groups; ++g)
    for (int s = 0; s < seeds; ++s) {
      p.I_over_J.push_back(1.0);
      p.imposed_I.push_back(1e-3 * (g + 1));
      p.I.push_back(1e-3 * (g + 1));
      p.J.push_back(1e-3 * (g + 1));
      p.phi.push_back(truth_phi + sigma * gaussian(rng));
      p.phi_err.push_back(reported);
      p.mu.push_back(0.4);
      p.mu_err.push_back(0.01);
    }
  double block_covered = 0.0;
  for (int g = 0; g < groups; ++g) {
    double mean = 0.0;
    for (int s = 0; s < seeds; ++s) mean += p.phi[g * seeds + s] / seeds;
    block_covered += std::abs(mean - truth_phi) <= reported / std::sqrt(double(seeds));
  }
  da::merge_replicates(p);
  ASSERT_EQ(p.size(), static_cast<std::size_t>(groups));
  double covered = 0.0;
  for (std::size_t g = 0; g < p.size(); ++g)
    covered += std::abs(p.phi[g] - truth_phi) <= p.phi_err[g];
  EXPECT_NEAR(covered / groups, 0.61, 0.04);
  EXPECT_NEAR(block_covered / groups, 0.16, 0.03);
}

TEST(Table, ConstantsTableHasTheSixNamedRows) {
  const da::FlowPoints p = make_points(collapsing_law(truth), 13);
  const da::MasterCurveFit g = da::fit_master_curves(p);
  const auto dir = std::filesystem::temp_directory_path() / "densus_test_constants";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "constants.tsv").string();
  da::write_named_values(path, {"test"}, da::constants_rows(g));
  const da::Table t = da::Table::read(path);
  const std::vector<double> values = t.numeric_column("value");
  const std::vector<double> errors = t.numeric_column("stderr");
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(t.cell(i, "name"), da::rheology_constant_names()[i]);
    EXPECT_EQ(values[i], g.fit.params[i]);
    EXPECT_EQ(errors[i], g.fit.stderrs[i]);
  }
  // The HDF5 copy holds the same numbers and the correlation matrix.
  const std::string h5_path = (dir / "constants.h5").string();
  da::write_constants_h5(h5_path, {"test"}, da::constants_rows(g), g.fit);
  const densus::H5Reader h5(h5_path);
  for (std::size_t i = 0; i < 6; ++i) {
    const std::string group = "constants/" + da::rheology_constant_names()[i];
    EXPECT_EQ(h5.attr_double(group, "value"), g.fit.params[i]);
    EXPECT_EQ(h5.attr_double(group, "stderr"), g.fit.stderrs[i]);
  }
  const densus::H5Matrix c = h5.dataset_matrix("correlation");
  ASSERT_EQ(c.rows, 6u);
  EXPECT_EQ(c(0, 0), 1.0);
  EXPECT_EQ(c(0, 1), g.fit.correlation(0, 1));
  EXPECT_EQ(h5.attr_string("correlation", "names").substr(0, 11), "alpha phi_c");
  EXPECT_EQ(h5.attr_string("/", "notes"), "test\n");
  std::filesystem::remove_all(dir);
}

TEST(Families, GroupedByIOverJWithinTolerance) {
  const auto fams = da::group_families({10.0, 0.1, 10.000001, 0.1, 1.0});
  ASSERT_EQ(fams.size(), 3u);
  EXPECT_EQ(fams[0].rows, (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(fams[2].rows, (std::vector<std::size_t>{0, 2}));
}
