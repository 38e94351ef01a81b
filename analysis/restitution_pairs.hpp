#pragma once
// Which frictionless points do not depend on the restitution e. The paper's SM: "at high
// shear rates for the frictionless grains one finds a dependence of mu vs I or phi on the value
// of e. We choose to only show data points which are independent of the choice of e (within the
// interval 0.1 to 0.9)" (the Fig. 2 inset). Here each campaign point run at several e (rows of
// equal I/J, imposed I and N; densus_export --param=restitution --param=inertial_number) is
// compared across its restitutions; the data decide, no constant of the paper enters.
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/flow_points.hpp"
#include "analysis/table.hpp"

namespace densus::analysis {

struct RestitutionCriteria {
  double z = 2.0;  ///< phi and mu of two restitutions agree within z combined standard errors
  /// ... or within these: smaller differences are not resolved, whatever the block errors say
  /// (at 1000 grains seeds scatter by up to 4 x the block error of phi, ~0.001-0.002;
  /// campaigns/VISCOUS_BRANCH.md). Twice the paper tier's target errors.
  double phi_unresolved = 0.002, mu_unresolved = 0.01;
  /// A pair whose combined error exceeds these cannot tell: "undecided", left out (a noisy
  /// pair would agree trivially).
  double phi_resolution = 0.01, mu_resolution = 0.03;
  double max_imbalance = kPressureImbalance;  ///< pressure_balanced() fails: not steady, left out
};

/// One campaign point at its restitutions (rows sorted by e), and the verdict.
struct RestitutionComparison {
  double I_over_J = 0.0, imposed_I = 0.0, n_grains = 0.0;
  std::vector<std::size_t> rows;  ///< table rows, in increasing e
  std::vector<double> e;
  /// The largest |phi_a - phi_b| and |mu_a - mu_b| over pairs of restitutions, and the largest
  /// in units of their combined standard errors.
  double max_dphi = 0.0, max_dphi_sigma = 0.0, max_dmu = 0.0, max_dmu_sigma = 0.0;
  /// The fewest contacts per grain over its runs (NaN without a `contacts` column): the SM
  /// finds the e-independent points "roughly" those with two or more; reported, not used.
  double min_contacts = 0.0;
  bool independent = false;
  std::string verdict;  ///< "independent", or why not
};

/// Groups the table's rows into campaign points and compares each across its restitutions.
/// Needs the columns I_over_J, inertial_number, restitution, phi, phi_err, mu, mu_err; uses
/// n_grains, pressure, wall_pressure and contacts when present. A point with one restitution
/// only is "undecided". Throws TableError on a missing column, and std::invalid_argument when
/// one point has two rows at the same e (merge replicates first).
std::vector<RestitutionComparison> compare_restitutions(const Table& points,
                                                        const RestitutionCriteria& criteria);

}  // namespace densus::analysis
