#pragma once
// The divergence of f_tau = mu/K and f_p = 1/K at jamming, Fig. 3c of PRL 109, 118305:
// f = A (phi_c - phi)^-n, the paper predicting n = 2 from Eq. 6 (f_p = b^2/(phi_c - phi)^2).
//
// Which variable carries the error. K is computed from the exact control numbers I, J and the
// fitted alpha, so f_p has no error of its own: all the scatter is in phi. The power law is
// therefore fitted as phi against f,
//   phi = phi_c - (A / f)^(1/n),
// weighted by phi_err; for f_tau the relative error of mu is added by effective variance,
//   sigma_k^2 = phi_err_k^2 + ((phi_c - phi_model_k) / n)^2 (mu_err_k / mu_k)^2,
// iterated three times. This form is defined for every point, including those whose measured
// phi lies above phi_c (where (phi_c - phi)^-n is not). The parameters are ln A and n
// (and phi_c if free); A and its error follow from ln A.
//
// phi_c: by default held at the global fit's value, so that n tests Eq. 6's prediction at the
// same critical point as the dashed lines of Fig. 3; phi_c can be freed, at the price of a
// strong correlation between phi_c and n. The uncertainty of the fixed phi_c and of alpha is
// not propagated into n and A (they are conditional on them).
#include "analysis/flow_points.hpp"
#include "analysis/nlls.hpp"

namespace densus::analysis {

enum class StressFunction {
  f_tau,  ///< mu / K, from Eq. 4 divided by (eta_f gamma_dot + alpha rho d^2 gamma_dot^2)
  f_p,    ///< 1 / K, from Eq. 5
};
const char* stress_function_name(StressFunction f);  ///< "f_tau", "f_p"

struct DivergenceFit {
  StressFunction function = StressFunction::f_p;
  double A = 0.0, A_err = 0.0;
  double n = 0.0, n_err = 0.0;
  double phi_c = 0.0, phi_c_err = 0.0;  ///< phi_c_err = 0 when held fixed
  bool phi_c_free = false;
  NllsResult fit;  ///< parameters ln_A, n [, phi_c]
};

/// f of every point: mu/K or 1/K with K = J + alpha I^2.
std::vector<double> stress_function_values(const FlowPoints& points, double alpha,
                                           StressFunction f);

/// Fits the divergence of f against phi. Starting n and A come from a weighted linear
/// regression of ln(phi_c - phi) on ln f over the points below phi_c. Throws FitError on too
/// few points, fewer than two points below phi_c, or no convergence.
DivergenceFit fit_divergence(const FlowPoints& points, double alpha, StressFunction f, double phi_c,
                             bool phi_c_free, const NllsOptions& options = {});

}  // namespace densus::analysis
