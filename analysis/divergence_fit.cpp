#include "analysis/divergence_fit.hpp"

#include <cmath>
#include <string>

#include "analysis/rheology.hpp"
#include "analysis/start_values.hpp"

namespace densus::analysis {

const char* stress_function_name(StressFunction f) {
  return f == StressFunction::f_tau ? "f_tau" : "f_p";
}

std::vector<double> stress_function_values(const FlowPoints& pts, double alpha, StressFunction f) {
  std::vector<double> v(pts.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double K = K_number(alpha, pts.I[k], pts.J[k]);
    v[k] = (f == StressFunction::f_tau ? pts.mu[k] : 1.0) / K;
  }
  return v;
}

DivergenceFit fit_divergence(const FlowPoints& pts, double alpha, StressFunction which,
                             double phi_c, bool phi_c_free, const NllsOptions& options) {
  const std::string what = std::string("divergence fit of ") + stress_function_name(which) +
                           " = A (phi_c - phi)^-n (Fig. 3c)";
  check_flow_points(pts, what);
  const std::size_t n_pts = pts.size();
  if (!(alpha >= 0.0) || !std::isfinite(phi_c))
    throw FitError(what + ": alpha must be >= 0 and phi_c finite");
  const std::vector<double> f = stress_function_values(pts, alpha, which);
  std::vector<double> ln_f(n_pts), rel_f(n_pts, 0.0);
  for (std::size_t k = 0; k < n_pts; ++k) {
    if (!(f[k] > 0.0))
      throw FitError(what + ": point " + std::to_string(k) + " has f <= 0 (mu <= 0?)");
    ln_f[k] = std::log(f[k]);
    if (which == StressFunction::f_tau) rel_f[k] = pts.mu_err[k] / pts.mu[k];
  }

  // Start: ln(phi_c - phi) = ln A / n - ln f / n, fitted over the points below phi_c.
  std::vector<double> x, y, s;
  for (std::size_t k = 0; k < n_pts; ++k)
    if (pts.phi[k] < phi_c) {
      x.push_back(ln_f[k]);
      y.push_back(std::log(phi_c - pts.phi[k]));
      s.push_back(pts.phi_err[k] / (phi_c - pts.phi[k]));
    }
  if (x.size() < 2)
    throw FitError(what + ": fewer than two points below phi_c = " + std::to_string(phi_c));
  const LineFit line = fit_line(x, y, s);
  if (!(line.slope < 0.0))
    throw FitError(what + ": f does not grow towards phi_c in the data (no divergence)");
  const double n0 = -1.0 / line.slope;

  NllsProblem pb;
  pb.what = what;
  pb.names = {"ln_A", "n"};
  pb.start = {line.intercept * n0, n0};
  if (phi_c_free) {
    pb.names.push_back("phi_c");
    pb.start.push_back(phi_c);
  }
  pb.y = pts.phi;
  pb.sigma = pts.phi_err;
  pb.model = [&ln_f, phi_c, phi_c_free](std::span<const double> p, std::span<double> out) {
    const double pc = phi_c_free ? p[2] : phi_c;
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = pc - std::exp((p[0] - ln_f[k]) / p[1]);
  };

  DivergenceFit r;
  r.function = which;
  r.phi_c_free = phi_c_free;
  const int passes = which == StressFunction::f_tau ? 3 : 1;
  for (int pass = 0; pass < passes; ++pass) {
    // Effective variance at the previous pass's (or the starting) parameters; for f_p,
    // rel_f = 0 and sigma is phi_err.
    for (std::size_t k = 0; k < n_pts; ++k) {
      const double gap = std::exp((pb.start[0] - ln_f[k]) / pb.start[1]);  // phi_c - phi_model
      const double t = gap / pb.start[1] * rel_f[k];
      pb.sigma[k] = std::sqrt(pts.phi_err[k] * pts.phi_err[k] + t * t);
    }
    r.fit = solve_nlls(pb, options);
    expect_converged(r.fit);
    pb.start = r.fit.params;
  }
  r.A = std::exp(r.fit.params[0]);
  r.A_err = r.A * r.fit.stderrs[0];
  r.n = r.fit.params[1];
  r.n_err = r.fit.stderrs[1];
  r.phi_c = phi_c_free ? r.fit.params[2] : phi_c;
  r.phi_c_err = phi_c_free ? r.fit.stderrs[2] : 0.0;
  return r;
}

}  // namespace densus::analysis
