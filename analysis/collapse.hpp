#pragma once
// The collapse test: does K = J + alpha I^2 bring the I/J families onto one master curve?
//
// Three measures, all in units of the measured standard errors:
//  1. chi2_red of Eqs. 6-7 fitted against K, against J alone and against I alone
//     (global_fit.hpp). A collapse in K must describe the data far better than either
//     single-regime number.
//  2. The spread between families at equal K. The normalised residuals r = (model - data)/err
//     of the K fit (phi and mu separately) are binned in log10 K. In each bin holding points of
//     two or more families, each family's mean residual rbar_f (over its n_f points there) is
//     compared with the bin's mean rbar: chi2_b = sum_f n_f (rbar_f - rbar)^2, with
//     (families in bin - 1) degrees of freedom. Summed over bins and both observables,
//     spread_chi2_red = sum chi2_b / sum dof is ~1 when the families sit on a common curve,
//     even one that Eqs. 6-7 describe imperfectly (a shared misfit cancels in rbar_f - rbar),
//     and >> 1 when families at the same K differ.
//  3. Per family: the rms and the mean of its normalised residuals, and its mean offset
//     data - model in the units of phi and mu (reported, for figures and diagnosis; not part
//     of the verdict: the offset says how far a family sits from the others, which a spread in
//     units of the errors does not).
//  4. Eq. 6 and Eq. 7 fitted alone (global_fit.hpp, fit_one_law), each with its own alpha: the
//     paper shares one alpha between phi and mu, and a joint fit whose two laws want
//     different alphas fails the spread and chi2 tests without saying why (reported, not part
//     of the verdict).
//  5. Eqs. 6-7 with one alpha in P^p and another in tau^p (global_fit.hpp, fit_two_alphas):
//     alpha_tau / alpha_P = 1 is the paper's single alpha; the ratio says how far the data's
//     mu sits from a function of phi alone (reported, not part of the verdict).
//
// Pass criterion (all three must hold; thresholds in CollapseCriterion):
//  (a) spread_chi2_red <= max_spread_chi2_red (default 2): families agree at equal K;
//  (b) chi2_red(K) <= max_chi2_red (default 3): the master curves describe the data;
//  (c) chi2_red(K) <= max_ratio_to_alternatives * min(chi2_red(J), chi2_red(I)) (default 0.5):
//      K does at least twice as well as the better of J alone and I alone.
// For a correct model and correct errors chi2_red ~ 1 +- sqrt(2/dof); the defaults leave
// room for errors from block averages being somewhat underestimated.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "analysis/flow_points.hpp"
#include "analysis/global_fit.hpp"

namespace densus::analysis {

struct CollapseCriterion {
  double max_spread_chi2_red = 2.0;
  double max_chi2_red = 3.0;
  double max_ratio_to_alternatives = 0.5;
  double bin_width_decades = 0.5;  ///< width of the log10 K bins of measure 2
};

/// Normalised residuals of one I/J family about the master curves in K.
struct FamilyResiduals {
  double I_over_J = 0.0;
  std::size_t n = 0;
  double rms_phi = 0.0, rms_mu = 0.0;    ///< rms of (model - data)/err
  double mean_phi = 0.0, mean_mu = 0.0;  ///< mean of (model - data)/err
  double offset_phi = 0.0, offset_mu = 0.0;  ///< mean of data - model [phi], [mu]
};

struct CollapseReport {
  static constexpr double nan() { return std::numeric_limits<double>::quiet_NaN(); }
  double chi2_red_K = 0.0, chi2_red_J = 0.0, chi2_red_I = 0.0;
  std::size_t dof_K = 0, dof_J = 0, dof_I = 0;
  double spread_chi2 = 0.0;
  std::size_t spread_dof = 0;    ///< 0 if no K bin holds two families (then (a) fails)
  double spread_chi2_red = 0.0;  ///< spread_chi2 / spread_dof
  std::vector<FamilyResiduals> families;
  /// Measure 4: alpha, its standard error and chi2_red of Eq. 6 (phi) and of Eq. 7 (mu) fitted
  /// alone; NaN when that fit fails (diagnostic_notes says why).
  double alpha_phi = nan(), alpha_phi_err = nan(), chi2_red_phi = nan();
  double alpha_mu = nan(), alpha_mu_err = nan(), chi2_red_mu = nan();
  /// Measure 5: alpha_P, alpha_tau with their errors, the ratio alpha_tau/alpha_P with its
  /// error (their correlation included) and chi2_red; NaN when the fit fails.
  double alpha_P = nan(), alpha_P_err = nan(), alpha_tau = nan(), alpha_tau_err = nan();
  double alpha_ratio = nan(), alpha_ratio_err = nan(), chi2_red_two_alphas = nan();
  std::string diagnostic_notes;  ///< why a fit of measures 4 or 5 failed, if one did
  CollapseCriterion criterion;
  bool pass = false;
  std::string verdict;  ///< one line: which parts of the criterion hold or fail
};

/// Runs the collapse test; `fit_K` is the global fit in K of the same points. Fits the two
/// alternatives itself (their undetermined constants are noted in the verdict).
CollapseReport test_collapse(const FlowPoints& points, const MasterCurveFit& fit_K,
                             const CollapseCriterion& criterion = {},
                             const NllsOptions& options = {});

}  // namespace densus::analysis
