#pragma once
// Weighted nonlinear least squares: a small wrapper over GSL's gsl_multifit_nlinear
// (trust region, Levenberg-Marquardt steps, More scaling, central finite-difference Jacobian).
//
// The data enter only as (y_k, sigma_k): the fit minimises
//   chi2 = sum_k ((model_k(p) - y_k) / sigma_k)^2,
// so every fit is weighted by the measured standard errors by construction.
//
// Covariance. GSL returns C = (J^T J)^-1 for the sigma-normalised Jacobian J, which is the
// parameter covariance if the sigma_k are the true errors. We report C scaled by the reduced
// chi2 only when chi2_red > 1 (CovarianceScaling::when_chi2_red_above_one, the default):
//  - chi2_red > 1 means scatter beyond the measured errors (errors underestimated, or a
//    model that does not quite describe the data), and the error bars are inflated to match;
//  - chi2_red < 1 does not shrink them below what the measured standard errors imply, since a
//    small chi2 over few points is as often luck as overestimated errors.
// `always` gives the plain "covariance scaled by the reduced chi2" (scipy's absolute_sigma =
// False); `never` trusts the measured errors as given.
#include <cstddef>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace densus::analysis {

/// A fit that cannot give a trustworthy number: too few points, bad input, a model that is
/// not finite, a parameter the data do not determine, or no convergence.
class FitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// model(params, out): the model's prediction for every datum (out.size() == y.size()).
using ModelFunction = std::function<void(std::span<const double>, std::span<double>)>;

struct NllsProblem {
  std::string what;                ///< names the fit in messages, e.g. "global fit (Eqs. 6-7)"
  std::vector<std::string> names;  ///< one name per parameter
  std::vector<double> start;       ///< starting values, same order as names
  std::vector<double> y;           ///< measured values
  std::vector<double> sigma;       ///< their standard errors (> 0)
  ModelFunction model;
};

enum class CovarianceScaling { never, always, when_chi2_red_above_one };

struct NllsOptions {
  std::size_t max_iterations = 1000;
  double xtol = 1e-10;  ///< relative step size test (GSL xtol)
  double gtol = 1e-10;  ///< scaled gradient test (GSL gtol)
  CovarianceScaling scaling = CovarianceScaling::when_chi2_red_above_one;
  /// For a fit whose chi2 alone is used (the collapse test's single-regime alternatives): a
  /// parameter the data leave undetermined, or a fit stopped in a flat valley, is recorded
  /// (NllsResult::undetermined, converged) instead of thrown. chi2 is then that of the best
  /// point reached, an upper bound of the minimum.
  bool chi2_only = false;
};

struct NllsResult {
  std::string what;
  std::vector<std::string> names;
  std::vector<double> params;
  std::vector<double> stderrs;     ///< sqrt of the diagonal of `covariance`
  std::vector<double> covariance;  ///< p x p, row-major, already scaled (see above)
  std::vector<double> residuals;   ///< (model - y)/sigma at the solution
  double chi2 = 0.0;
  std::size_t n_data = 0;
  std::size_t dof = 0;  ///< n_data - n_params (>= 1)
  double chi2_red = 0.0;
  double covariance_scale = 1.0;  ///< factor applied to (J^T J)^-1
  bool converged = false;
  std::string status;  ///< GSL's message and the stopping test that fired
  std::size_t iterations = 0;
  /// Parameters the data do not determine (only with NllsOptions::chi2_only; stderr 0).
  std::vector<std::string> undetermined;

  std::size_t index(std::string_view name) const;  ///< throws std::out_of_range
  double value(std::string_view name) const { return params[index(name)]; }
  double stderr_of(std::string_view name) const { return stderrs[index(name)]; }
  /// covariance_ij / (stderr_i stderr_j); exactly 1 on the diagonal (also for a parameter the
  /// data do not determine, whose stderr is 0).
  double correlation(std::size_t i, std::size_t j) const;
};

/// Runs the fit. Throws FitError on bad input (sizes, non-finite data, sigma <= 0, fewer data
/// than parameters + 1), a model that is not finite at the start, non-finite results, or a
/// parameter left undetermined (singular J^T J). Non-convergence is NOT thrown here: it is
/// reported in `converged`/`status`; callers that publish numbers call expect_converged.
NllsResult solve_nlls(const NllsProblem& problem, const NllsOptions& options = {});

/// Throws FitError (naming the fit and GSL's status) unless `fit.converged`.
const NllsResult& expect_converged(const NllsResult& fit);

}  // namespace densus::analysis
