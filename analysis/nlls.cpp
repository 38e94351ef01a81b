#include "analysis/nlls.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>

namespace densus::analysis {
namespace {

/// Turns GSL's abort-on-error handler off for the lifetime of a fit, and restores it.
class GslErrorHandlerOff {
 public:
  GslErrorHandlerOff() : previous_(gsl_set_error_handler_off()) {}
  ~GslErrorHandlerOff() { gsl_set_error_handler(previous_); }
  GslErrorHandlerOff(const GslErrorHandlerOff&) = delete;
  GslErrorHandlerOff& operator=(const GslErrorHandlerOff&) = delete;

 private:
  gsl_error_handler_t* previous_;
};

struct Context {
  const NllsProblem* problem;
  std::vector<double> model;
  std::exception_ptr error;  ///< an exception from the model, kept out of GSL's C frames
};

/// f_k = (model_k(p) - y_k) / sigma_k. A non-finite model value is passed on as NaN: GSL's
/// trust region then rejects the trial step and shrinks the radius.
int whitened_residuals(const gsl_vector* x, void* params, gsl_vector* f) {
  auto& ctx = *static_cast<Context*>(params);
  const NllsProblem& pb = *ctx.problem;
  try {
    std::vector<double> p(x->size);
    for (std::size_t i = 0; i < x->size; ++i) p[i] = gsl_vector_get(x, i);
    pb.model(p, ctx.model);
  } catch (...) {
    ctx.error = std::current_exception();
    return GSL_EBADFUNC;
  }
  for (std::size_t k = 0; k < pb.y.size(); ++k)
    gsl_vector_set(f, k, (ctx.model[k] - pb.y[k]) / pb.sigma[k]);
  return GSL_SUCCESS;
}

struct WorkspaceDeleter {
  void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};
struct VectorDeleter {
  void operator()(gsl_vector* v) const { gsl_vector_free(v); }
};
struct MatrixDeleter {
  void operator()(gsl_matrix* m) const { gsl_matrix_free(m); }
};

void check_problem(const NllsProblem& pb) {
  const std::size_t n = pb.y.size(), p = pb.start.size();
  if (!pb.model) throw FitError(pb.what + ": no model function");
  if (pb.names.size() != p)
    throw FitError(pb.what + ": " + std::to_string(pb.names.size()) + " names for " +
                   std::to_string(p) + " parameters");
  if (pb.sigma.size() != n)
    throw FitError(pb.what + ": " + std::to_string(n) + " values but " +
                   std::to_string(pb.sigma.size()) + " standard errors");
  if (p == 0) throw FitError(pb.what + ": no parameters to fit");
  if (n <= p)
    throw FitError(pb.what + ": too few points: " + std::to_string(n) + " data for " +
                   std::to_string(p) + " parameters (need at least " + std::to_string(p + 1) + ")");
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(pb.y[k]))
      throw FitError(pb.what + ": datum " + std::to_string(k) + " is not finite");
    if (!std::isfinite(pb.sigma[k]) || !(pb.sigma[k] > 0.0))
      throw FitError(pb.what + ": standard error of datum " + std::to_string(k) +
                     " must be positive and finite");
  }
  for (std::size_t i = 0; i < p; ++i)
    if (!std::isfinite(pb.start[i]))
      throw FitError(pb.what + ": starting value of " + pb.names[i] + " is not finite");
}

}  // namespace

std::size_t NllsResult::index(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  throw std::out_of_range(what + ": no parameter named '" + std::string(name) + "'");
}

double NllsResult::correlation(std::size_t i, std::size_t j) const {
  if (i == j) return 1.0;
  const std::size_t p = params.size();
  return covariance[i * p + j] / (stderrs[i] * stderrs[j]);
}

NllsResult solve_nlls(const NllsProblem& pb, const NllsOptions& options) {
  check_problem(pb);
  const std::size_t n = pb.y.size(), p = pb.start.size();
  GslErrorHandlerOff handler_off;
  Context ctx{&pb, std::vector<double>(n), nullptr};

  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = whitened_residuals;
  fdf.df = nullptr;  // finite differences
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = p;
  fdf.params = &ctx;

  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  params.trs = gsl_multifit_nlinear_trs_lm;
  params.scale = gsl_multifit_nlinear_scale_more;
  params.fdtype = GSL_MULTIFIT_NLINEAR_CTRDIFF;
  params.h_df = std::cbrt(std::numeric_limits<double>::epsilon());  // optimal for central diff

  std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p));
  std::unique_ptr<gsl_vector, VectorDeleter> x0(gsl_vector_alloc(p));
  if (!w || !x0) throw FitError(pb.what + ": cannot allocate the GSL workspace");
  for (std::size_t i = 0; i < p; ++i) gsl_vector_set(x0.get(), i, pb.start[i]);

  // The model must be finite where the fit starts: otherwise the start is wrong, not the data.
  {
    std::vector<double> m(n);
    pb.model(pb.start, m);
    for (std::size_t k = 0; k < n; ++k)
      if (!std::isfinite(m[k]))
        throw FitError(pb.what + ": model is not finite at the starting values (datum " +
                       std::to_string(k) + ")");
  }

  int status = gsl_multifit_nlinear_init(x0.get(), &fdf, w.get());
  int info = 0;
  if (status == GSL_SUCCESS)
    status = gsl_multifit_nlinear_driver(options.max_iterations, options.xtol, options.gtol, 0.0,
                                         nullptr, nullptr, &info, w.get());
  if (ctx.error) std::rethrow_exception(ctx.error);
  // GSL stops with "no progress" when no trial step from the start lowers chi2. That is the
  // case when the start is already the minimum (e.g. a parameter found in closed form, or the
  // solution of a previous pass with nearly the same weights), which we accept only if the
  // Gauss-Newton step from there, (J^T J)^-1 J^T f, is below 1e-3 of every parameter's
  // standard error: the start is then the minimum to far better than the data can tell.
  bool started_at_minimum = false;
  if (status == GSL_EMAXITER && info == GSL_ENOPROG) {
    const gsl_matrix* jac0 = gsl_multifit_nlinear_jac(w.get());
    const gsl_vector* f0 = gsl_multifit_nlinear_residual(w.get());
    std::unique_ptr<gsl_matrix, MatrixDeleter> c0(gsl_matrix_alloc(p, p));
    gsl_multifit_nlinear_covar(jac0, 1e-9, c0.get());
    std::vector<double> g(p, 0.0);  // J^T f
    for (std::size_t i = 0; i < p; ++i)
      for (std::size_t k = 0; k < n; ++k)
        g[i] += gsl_matrix_get(jac0, k, i) * gsl_vector_get(f0, k);
    bool small = true;  // an undetermined parameter (zero row) has step 0 <= 0
    for (std::size_t i = 0; i < p; ++i) {
      double step = 0.0;
      for (std::size_t j = 0; j < p; ++j) step += gsl_matrix_get(c0.get(), i, j) * g[j];
      const double sd = std::sqrt(gsl_matrix_get(c0.get(), i, i));
      if (!(std::abs(step) <= 1e-3 * sd)) small = false;
    }
    if (small) {
      status = GSL_SUCCESS;
      started_at_minimum = true;
    }
  }

  NllsResult r;
  r.what = pb.what;
  r.names = pb.names;
  r.n_data = n;
  r.dof = n - p;
  r.iterations = gsl_multifit_nlinear_niter(w.get());
  r.converged = (status == GSL_SUCCESS);
  r.status = std::string(gsl_strerror(status));
  if (started_at_minimum)
    r.status += " (the start is already the minimum)";
  else if (r.converged)
    r.status += info == 1 ? " (small step)" : info == 2 ? " (small gradient)" : "";
  else if (info == GSL_ENOPROG)
    r.status += " (no step reduced chi2 from the start)";

  const gsl_vector* x = gsl_multifit_nlinear_position(w.get());
  const gsl_vector* f = gsl_multifit_nlinear_residual(w.get());
  r.params.resize(p);
  for (std::size_t i = 0; i < p; ++i) {
    r.params[i] = gsl_vector_get(x, i);
    if (!std::isfinite(r.params[i]))
      throw FitError(pb.what + ": parameter " + pb.names[i] + " is not finite after the fit");
  }
  r.residuals.resize(n);
  for (std::size_t k = 0; k < n; ++k) r.residuals[k] = gsl_vector_get(f, k);
  double fnorm = gsl_blas_dnrm2(f);
  r.chi2 = fnorm * fnorm;
  if (!std::isfinite(r.chi2)) throw FitError(pb.what + ": chi2 is not finite after the fit");
  r.chi2_red = r.chi2 / static_cast<double>(r.dof);

  // Covariance (J^T J)^-1 by pivoted QR of J. GSL drops columns with |R_kk| <= 1e-9 |R_11|
  // (well above the ~1e-11 relative noise of the central-difference Jacobian) and returns
  // zero rows for them: such a parameter is not determined by the data. (Eq. 8 alone, for
  // instance, gives R_kk/R_11 ~ 1e-11 for one of its four constants; see mu_of_phi_fit.hpp.)
  std::unique_ptr<gsl_matrix, MatrixDeleter> covar(gsl_matrix_alloc(p, p));
  const gsl_matrix* jac = gsl_multifit_nlinear_jac(w.get());
  gsl_multifit_nlinear_covar(jac, 1e-9, covar.get());
  switch (options.scaling) {
    case CovarianceScaling::never:
      r.covariance_scale = 1.0;
      break;
    case CovarianceScaling::always:
      r.covariance_scale = r.chi2_red;
      break;
    case CovarianceScaling::when_chi2_red_above_one:
      r.covariance_scale = r.chi2_red > 1.0 ? r.chi2_red : 1.0;
      break;
  }
  r.covariance.resize(p * p);
  r.stderrs.resize(p);
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = 0; j < p; ++j)
      r.covariance[i * p + j] = r.covariance_scale * gsl_matrix_get(covar.get(), i, j);
  for (std::size_t i = 0; i < p; ++i) {
    const double var = r.covariance[i * p + i];
    if (!(var > 0.0) || !std::isfinite(var)) {
      if (!options.chi2_only)
        throw FitError(pb.what + ": parameter " + pb.names[i] +
                       " is not determined by the data (singular J^T J)");
      r.undetermined.push_back(pb.names[i]);
      r.stderrs[i] = 0.0;
      continue;
    }
    r.stderrs[i] = std::sqrt(var);
  }
  return r;
}

const NllsResult& expect_converged(const NllsResult& fit) {
  if (!fit.converged)
    throw FitError(fit.what + ": did not converge after " + std::to_string(fit.iterations) +
                   " iterations: " + fit.status);
  return fit;
}

}  // namespace densus::analysis
