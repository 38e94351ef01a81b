#include "analysis/dissipation_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/start_values.hpp"

namespace densus::analysis {
namespace {

/// Weighted least squares y = c g through the origin: c and chi2.
std::pair<double, double> fit_through_origin(std::span<const double> g, std::span<const double> y,
                                             std::span<const double> s) {
  double sgy = 0.0, sgg = 0.0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    const double w = 1.0 / (s[k] * s[k]);
    sgy += w * g[k] * y[k];
    sgg += w * g[k] * g[k];
  }
  const double c = sgy / sgg;
  double chi2 = 0.0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    const double r = (y[k] - c * g[k]) / s[k];
    chi2 += r * r;
  }
  return {c, chi2};
}

}  // namespace

DissipationFractionFit fit_dissipation_fraction(const std::string& name, std::span<const double> I,
                                                std::span<const double> J,
                                                std::span<const double> fraction,
                                                std::span<const double> fraction_err, double alpha,
                                                bool alpha_free, const NllsOptions& options) {
  const std::string what = "fit of dissipation fraction " + name + " = c J/(J + alpha I^2)";
  const std::size_t n = I.size();
  if (J.size() != n || fraction.size() != n || fraction_err.size() != n)
    throw FitError(what + ": columns of different lengths");
  for (std::size_t k = 0; k < n; ++k)
    if (!(I[k] > 0.0) || !(J[k] > 0.0) || !std::isfinite(I[k]) || !std::isfinite(J[k]))
      throw FitError(what + ": point " + std::to_string(k) + ": I and J must be positive");
  if (!alpha_free && !(alpha >= 0.0 && std::isfinite(alpha)))
    throw FitError(what + ": the fixed alpha must be finite and >= 0");
  if (n < (alpha_free ? 3u : 2u)) throw FitError(what + ": too few points: " + std::to_string(n));

  std::vector<double> g(n);
  const auto shares = [&](double a) {
    for (std::size_t k = 0; k < n; ++k) g[k] = viscous_share(a, I[k], J[k]);
  };
  double alpha0 = alpha;
  if (alpha_free) {
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      lo = std::min(lo, J[k] / (I[k] * I[k]));
      hi = std::max(hi, J[k] / (I[k] * I[k]));
    }
    double best = std::numeric_limits<double>::infinity();
    for (const double a : log_grid(lo / 100.0, hi * 100.0, 400)) {
      shares(a);
      const double chi2 = fit_through_origin(g, fraction, fraction_err).second;
      if (chi2 < best) {
        best = chi2;
        alpha0 = a;
      }
    }
  }
  shares(alpha0);

  NllsProblem pb;
  pb.what = what;
  pb.names = {"c"};
  pb.start = {fit_through_origin(g, fraction, fraction_err).first};
  if (alpha_free) {
    pb.names.push_back("alpha");
    pb.start.push_back(alpha0);
  }
  pb.y.assign(fraction.begin(), fraction.end());
  pb.sigma.assign(fraction_err.begin(), fraction_err.end());
  const std::vector<double> Iv(I.begin(), I.end()), Jv(J.begin(), J.end());
  pb.model = [Iv, Jv, alpha, alpha_free](std::span<const double> p, std::span<double> out) {
    const double a = alpha_free ? p[1] : alpha;
    for (std::size_t k = 0; k < out.size(); ++k)  // K <= 0 for a trial alpha < 0: NaN rejects it
      out[k] = Jv[k] + a * Iv[k] * Iv[k] > 0.0 ? p[0] * viscous_share(a, Iv[k], Jv[k])
                                               : std::numeric_limits<double>::quiet_NaN();
  };

  DissipationFractionFit r;
  r.name = name;
  r.alpha_free = alpha_free;
  r.fit = solve_nlls(pb, options);
  expect_converged(r.fit);
  r.c = r.fit.params[0];
  r.c_err = r.fit.stderrs[0];
  r.alpha = alpha_free ? r.fit.params[1] : alpha;
  r.alpha_err = alpha_free ? r.fit.stderrs[1] : 0.0;
  return r;
}

}  // namespace densus::analysis
