#include "analysis/start_values.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/nlls.hpp"

namespace densus::analysis {
namespace {

std::size_t points_for(double lo, double hi, double per_decade) {
  return static_cast<std::size_t>(std::ceil(per_decade * std::log10(hi / lo))) + 2;
}

}  // namespace

LineFit fit_line(std::span<const double> x, std::span<const double> y,
                 std::span<const double> sigma) {
  double s = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double w = 1.0 / (sigma[k] * sigma[k]);
    s += w;
    sx += w * x[k];
    sy += w * y[k];
    sxx += w * x[k] * x[k];
    sxy += w * x[k] * y[k];
  }
  // Centred form for accuracy: det = s * sum w (x - xbar)^2.
  const double xbar = sx / s, ybar = sy / s;
  const double sxx_c = sxx - s * xbar * xbar, sxy_c = sxy - s * xbar * ybar;
  if (x.size() < 2 || !(sxx_c > 1e-14 * std::max(sxx, 1e-300)))
    throw FitError("linear regression for starting values: fewer than two distinct x values");
  LineFit f;
  f.slope = sxy_c / sxx_c;
  f.intercept = ybar - f.slope * xbar;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double r = (y[k] - f.intercept - f.slope * x[k]) / sigma[k];
    f.chi2 += r * r;
  }
  return f;
}

std::vector<double> log_grid(double lo, double hi, std::size_t n) {
  std::vector<double> g(n);
  const double a = std::log(lo), b = std::log(hi);
  for (std::size_t i = 0; i < n; ++i)
    g[i] = std::exp(a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1));
  return g;
}

PhiLawStart start_phi_law(std::span<const double> sqrt_K, std::span<const double> phi,
                          std::span<const double> phi_err) {
  const LineFit line = fit_line(sqrt_K, phi, phi_err);
  return {line.intercept, -line.slope, line.chi2};
}

MuLawStart start_mu_law(std::span<const double> sqrt_K, std::span<const double> mu,
                        std::span<const double> mu_err) {
  const auto [lo, hi] = std::minmax_element(sqrt_K.begin(), sqrt_K.end());
  MuLawStart best;
  best.chi2 = std::numeric_limits<double>::infinity();
  std::vector<double> u(sqrt_K.size());
  for (const double s0 : log_grid(*lo / 100.0, *hi * 100.0, points_for(*lo / 100, *hi * 100, 20))) {
    for (std::size_t k = 0; k < u.size(); ++k) u[k] = 1.0 / (1.0 + s0 / sqrt_K[k]);
    const LineFit line = fit_line(u, mu, mu_err);
    if (line.chi2 < best.chi2) best = {line.intercept, line.intercept + line.slope, s0, line.chi2};
  }
  return best;
}

double start_alpha(std::span<const double> I, std::span<const double> J,
                   std::span<const double> phi, std::span<const double> phi_err,
                   std::span<const double> mu, std::span<const double> mu_err) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (std::size_t k = 0; k < I.size(); ++k) {
    lo = std::min(lo, J[k] / (I[k] * I[k]));
    hi = std::max(hi, J[k] / (I[k] * I[k]));
  }
  lo /= 100.0;
  hi *= 100.0;
  double best_alpha = lo, best_chi2 = std::numeric_limits<double>::infinity();
  std::vector<double> x(I.size());
  for (const double alpha : log_grid(lo, hi, points_for(lo, hi, 30))) {
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::sqrt(J[k] + alpha * I[k] * I[k]);
    const double chi2 = start_phi_law(x, phi, phi_err).chi2 + start_mu_law(x, mu, mu_err).chi2;
    if (chi2 < best_chi2) {
      best_chi2 = chi2;
      best_alpha = alpha;
    }
  }
  return best_alpha;
}

}  // namespace densus::analysis
