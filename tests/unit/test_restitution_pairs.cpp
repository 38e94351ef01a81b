// Which frictionless points do not depend on e (the Fig. 2 inset's rule): made-up tables whose
// two restitutions agree, differ, are too noisy to tell, are not steady, or lack a partner.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "analysis/restitution_pairs.hpp"
#include "analysis/table.hpp"

namespace da = densus::analysis;

namespace {
const std::string header =
    "I_over_J\tinertial_number\trestitution\tn_grains\tphi\tphi_err\tmu\tmu_err\tpressure\t"
    "wall_pressure\n";

/// One row: I/J, I, e, phi +- phi_err, mu +- mu_err, band pressure (load 1).
std::string row(double IJ, double I, double e, double phi, double phi_err, double mu, double mu_err,
                double pressure = 1.0) {
  std::ostringstream s;
  s << IJ << '\t' << I << '\t' << e << "\t1000\t" << phi << '\t' << phi_err << '\t' << mu << '\t'
    << mu_err << '\t' << pressure << "\t1\n";
  return s.str();
}

std::vector<da::RestitutionComparison> compare(const std::string& rows) {
  std::istringstream in(header + rows);
  return da::compare_restitutions(da::Table::parse(in, "mu0.tsv"), {});
}
}  // namespace

TEST(RestitutionPairs, PointsThatAgreeWithinTheirErrorsAreIndependent) {
  const auto p = compare(row(100, 0.01, 0.9, 0.830, 0.002, 0.160, 0.006) +
                         row(10, 0.1, 0.9, 0.790, 0.001, 0.300, 0.004) +
                         row(100, 0.01, 0.1, 0.833, 0.002, 0.165, 0.006));  // 1.1 and 0.6 sigma
  ASSERT_EQ(p.size(), 2u);
  EXPECT_TRUE(p[0].independent) << p[0].verdict;
  EXPECT_EQ(p[0].verdict, "independent");
  ASSERT_EQ(p[0].e.size(), 2u);
  EXPECT_DOUBLE_EQ(p[0].e[0], 0.1);  // sorted by e
  EXPECT_EQ(p[0].rows[0], 2u);
  EXPECT_NEAR(p[0].max_dphi, 0.003, 1e-12);
  EXPECT_NEAR(p[0].max_dphi_sigma, 0.003 / std::hypot(0.002, 0.002), 1e-9);
  EXPECT_TRUE(std::isnan(p[0].min_contacts));  // no contacts column
  EXPECT_FALSE(p[1].independent);              // I/J = 10 ran at one e only
  EXPECT_EQ(p[1].verdict, "undecided: one restitution only");
}

TEST(RestitutionPairs, ADifferenceOfFiveSigmaInPhiOrMuDependsOnE) {
  const auto p = compare(row(100, 0.3, 0.9, 0.700, 0.002, 0.30, 0.01) +
                         row(100, 0.3, 0.1, 0.714, 0.002, 0.30, 0.01) +  // phi: 4.9 sigma
                         row(1000, 0.3, 0.9, 0.750, 0.002, 0.30, 0.004) +
                         row(1000, 0.3, 0.1, 0.750, 0.002, 0.33, 0.004));  // mu: 5.3 sigma
  ASSERT_EQ(p.size(), 2u);
  for (const auto& q : p) {
    EXPECT_FALSE(q.independent);
    EXPECT_EQ(q.verdict.rfind("depends on e", 0), 0u) << q.verdict;
  }
  EXPECT_GT(p[0].max_dphi_sigma, 4.5);
  EXPECT_GT(p[1].max_dmu_sigma, 5.0);
}

TEST(RestitutionPairs, ADifferenceBelowTheResolvedOneIsNoDependence) {
  // phi differs by 0.0015 at 3.5 sigma of tiny block errors, mu by 0.008 at 4 sigma: both below
  // what 1000-grain seeds resolve (0.002, 0.01), so independent; 0.0025 in phi is not.
  const auto p = compare(row(1e4, 0.03, 0.9, 0.7900, 0.0003, 0.300, 0.0014) +
                         row(1e4, 0.03, 0.1, 0.7915, 0.0003, 0.308, 0.0014) +
                         row(1e3, 0.03, 0.9, 0.7900, 0.0003, 0.300, 0.0014) +
                         row(1e3, 0.03, 0.1, 0.7925, 0.0003, 0.300, 0.0014));
  ASSERT_EQ(p.size(), 2u);
  EXPECT_GT(p[0].max_dphi_sigma, 3.0);
  EXPECT_GT(p[0].max_dmu_sigma, 3.0);
  EXPECT_TRUE(p[0].independent) << p[0].verdict;
  EXPECT_FALSE(p[1].independent);
  EXPECT_EQ(p[1].verdict.rfind("depends on e: |d phi| = 0.0025", 0), 0u) << p[1].verdict;
}

TEST(RestitutionPairs, NoisyOrUnsteadyPairsAreLeftOut) {
  // Errors of 0.02 in phi agree with anything: undecided. A band carrying 0.8 of the load is
  // still relaxing: not steady, whatever its values.
  const auto p = compare(
      row(1e4, 0.3, 0.9, 0.55, 0.02, 0.24, 0.003) + row(1e4, 0.3, 0.1, 0.57, 0.02, 0.24, 0.003) +
      row(1, 0.01, 0.9, 0.78, 0.002, 0.30, 0.01) + row(1, 0.01, 0.1, 0.78, 0.002, 0.30, 0.01, 0.8));
  ASSERT_EQ(p.size(), 2u);
  EXPECT_FALSE(p[0].independent);
  EXPECT_EQ(p[0].verdict.rfind("undecided: combined errors", 0), 0u) << p[0].verdict;
  EXPECT_FALSE(p[1].independent);
  EXPECT_EQ(p[1].verdict, "not steady at e = 0.1 (band P 0.8 of the load)");
}

TEST(RestitutionPairs, TwoRowsAtOneRestitutionOrAMissingColumnAreErrors) {
  EXPECT_THROW(compare(row(10, 0.1, 0.9, 0.79, 0.001, 0.3, 0.004) +
                       row(10, 0.1, 0.9, 0.79, 0.001, 0.3, 0.004)),
               std::invalid_argument);
  std::istringstream in(
      "I_over_J\tinertial_number\tphi\tphi_err\tmu\tmu_err\n1\t0.1\t0.7\t0.01\t0.3\t0.01\n");
  EXPECT_THROW(da::compare_restitutions(da::Table::parse(in, "no_e.tsv"), {}), da::TableError);
}
