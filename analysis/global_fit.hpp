#pragma once
// The global fit of PRL 109, 118305, Eqs. 6-7: phi(K) and mu(K) fitted jointly to all points
// of all I/J families, with K = J + alpha I^2 and alpha shared by both laws. The residual
// vector is [ (phi_model - phi)/phi_err for every point, (mu_model - mu)/mu_err for every
// point ], so a point's phi and mu weigh by their own measured standard errors.
//
// The same two laws can be fitted against another control number, which is what the collapse
// test compares (collapse.hpp): J alone (the viscous scaling, alpha = 0) or I alone
// (the inertial scaling K = I^2; alpha is then not identifiable apart from b and sqrt_K0,
// which absorb it: phi = phi_c - b' I is the dry granular law).
#include <string>
#include <vector>

#include "analysis/flow_points.hpp"
#include "analysis/nlls.hpp"
#include "analysis/rheology.hpp"

namespace densus::analysis {

/// The control number the master curves are fitted against.
enum class Scaling {
  K,       ///< K = J + alpha I^2, alpha fitted (6 parameters)
  J_only,  ///< K = J (5 parameters)
  I_only,  ///< K = I^2 (5 parameters; b and sqrt_K0 then refer to I, not to sqrt(K))
};
const char* scaling_name(Scaling s);  ///< "K", "J_only", "I_only"

struct MasterCurveFit {
  Scaling scaling = Scaling::K;
  /// The fitted constants; for J_only alpha = 0, for I_only alpha = 1 with J left out of K.
  RheologyConstants constants;
  /// Parameters in the order alpha (K only), phi_c, b, mu_c, mu_F, sqrt_K0.
  NllsResult fit;

  /// The control number of one point under this fit's scaling.
  double control_number(double I, double J) const;
};

/// Fits Eqs. 6-7 to the points. Starting values come from the data (start_values.hpp).
/// Throws std::invalid_argument on bad points and FitError on too few points (fewer than 4
/// for K: 2n data must exceed the 6 parameters), an undetermined parameter or no convergence.
MasterCurveFit fit_master_curves(const FlowPoints& points, Scaling scaling = Scaling::K,
                                 const NllsOptions& options = {});

/// One of the two laws fitted alone against K = J + alpha I^2, with its own alpha: Eq. 6
/// (alpha, phi_c, b; the mu column unused) or Eq. 7 (alpha, mu_c, mu_F, sqrt_K0). The paper
/// shares one alpha between them; whether the data's phi and mu want the same one is a test
/// of that (collapse.hpp). Started from `from` (a joint fit of the same points). Throws as
/// fit_master_curves.
enum class OneLaw { phi, mu };
NllsResult fit_one_law(const FlowPoints& points, OneLaw law, const RheologyConstants& from,
                       const NllsOptions& options = {});

/// Eqs. 6-7 with one alpha in P^p and another in tau^p (the paper's Eqs. 4-5 share one):
/// K_P = J + alpha_P I^2 sets phi = phi(K_P) and the mu(K_P) of Eq. 7, and
/// mu = mu(K_P) (J + alpha_tau I^2)/(J + alpha_P I^2), so that mu is not a function of phi
/// alone unless alpha_tau = alpha_P. Parameters alpha_P, alpha_tau, phi_c, b, mu_c, mu_F,
/// sqrt_K0, started from `from` (a joint fit). Throws as fit_master_curves.
NllsResult fit_two_alphas(const FlowPoints& points, const RheologyConstants& from,
                          const NllsOptions& options = {});

/// The control number of every point under the fit's scaling.
std::vector<double> control_numbers(const MasterCurveFit& fit, const FlowPoints& points);

/// Restricts the points to the fitted range K = J + alpha I^2 <= max_K (flow_points.hpp's
/// beyond_K), alpha from a K fit of the points kept: starting from all of them, re-selected with
/// each new alpha until the kept set repeats (the range and its alpha agree). Returns one
/// message per point left out and one for the settled range; throws std::runtime_error when it
/// does not settle in 20 rounds, and the fits' errors when a round cannot be fitted.
std::vector<std::string> keep_fitted_K_range(FlowPoints& points, double max_K,
                                             const NllsOptions& options = {});

}  // namespace densus::analysis
