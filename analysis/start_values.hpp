#pragma once
// Starting values for the nonlinear fits, taken from the data alone (never from the paper).
//
// Both laws are linear in all but one of their parameters once K is known:
//   Eq. 6: phi = phi_c - b x,            x = sqrt(K)              (linear in phi_c, b);
//   Eq. 7: mu  = mu_c + (mu_F - mu_c) u,  u = 1/(1 + sqrt_K0/x)   (linear in mu_c, mu_F - mu_c
//                                                                  at fixed sqrt_K0).
// So the starting point is found by profiling: a log-grid scan over the one nonlinear
// parameter, with closed-form weighted linear regression for the others at each grid value,
// keeping the grid value of least chi2. For the global fit the scan over alpha profiles the
// summed chi2 of both laws (the mu law's own scan over sqrt_K0 nested inside).
#include <cstddef>
#include <span>
#include <vector>

namespace densus::analysis {

/// Weighted least-squares line y = intercept + slope x, with its chi2.
struct LineFit {
  double intercept = 0.0;
  double slope = 0.0;
  double chi2 = 0.0;
};
/// Closed-form weighted regression; needs >= 2 distinct x (throws FitError otherwise).
LineFit fit_line(std::span<const double> x, std::span<const double> y,
                 std::span<const double> sigma);

/// n values log-spaced from lo to hi inclusive (lo, hi > 0, n >= 2).
std::vector<double> log_grid(double lo, double hi, std::size_t n);

/// Starting phi_c, b of Eq. 6 for given x = sqrt(K).
struct PhiLawStart {
  double phi_c = 0.0, b = 0.0, chi2 = 0.0;
};
PhiLawStart start_phi_law(std::span<const double> sqrt_K, std::span<const double> phi,
                          std::span<const double> phi_err);

/// Starting mu_c, mu_F, sqrt_K0 of Eq. 7 for given x = sqrt(K): scan of sqrt_K0 over
/// [min x / 100, 100 max x], 20 values per decade.
struct MuLawStart {
  double mu_c = 0.0, mu_F = 0.0, sqrt_K0 = 0.0, chi2 = 0.0;
};
MuLawStart start_mu_law(std::span<const double> sqrt_K, std::span<const double> mu,
                        std::span<const double> mu_err);

/// Starting alpha: scan over [min(J/I^2)/100, 100 max(J/I^2)] (the data's inverse Stokes
/// numbers, widened by two decades each side), 30 values per decade, minimising the summed
/// profile chi2 of Eqs. 6 and 7 with K = J + alpha I^2.
double start_alpha(std::span<const double> I, std::span<const double> J,
                   std::span<const double> phi, std::span<const double> phi_err,
                   std::span<const double> mu, std::span<const double> mu_err);

}  // namespace densus::analysis
