#include "analysis/mu_of_phi_fit.hpp"

#include <algorithm>
#include <cmath>

namespace densus::analysis {
namespace {

/// dmu/dphi of Eq. 8 in the fitted (smooth) form, mu_of_phi_smooth.
double slope_of_mu_of_phi(double phi_c, double mu_c, double mu_F, double c, double phi) {
  const double d = std::max(phi_c - phi, -0.5 * c);
  return -(mu_F - mu_c) * c / ((d + c) * (d + c));
}

}  // namespace

MuOfPhiFit fit_mu_of_phi(const FlowPoints& pts, const RheologyConstants& global,
                         const NllsOptions& options) {
  const std::string what = "direct fit of mu(phi), Eq. 8";
  check_flow_points(pts, what);
  const std::size_t n = pts.size();
  const double phi_c = global.phi_c;
  if (!std::isfinite(phi_c)) throw FitError(what + ": phi_c is not finite");

  NllsProblem pb;
  pb.what = what;
  pb.names = {"mu_c", "mu_F", "b_sqrt_K0"};
  pb.start = {global.mu_c, global.mu_F, global.b * global.sqrt_K0};
  pb.y = pts.mu;
  pb.sigma.resize(n);
  pb.model = [&pts, phi_c](std::span<const double> p, std::span<double> out) {
    for (std::size_t k = 0; k < out.size(); ++k)
      out[k] = mu_of_phi_smooth(phi_c, p[0], p[1], p[2], pts.phi[k]);
  };

  MuOfPhiFit result;
  for (int pass = 0; pass < 3; ++pass) {
    const std::vector<double>& p = pb.start;
    for (std::size_t k = 0; k < n; ++k) {
      const double s = slope_of_mu_of_phi(phi_c, p[0], p[1], p[2], pts.phi[k]);
      pb.sigma[k] =
          std::sqrt(pts.mu_err[k] * pts.mu_err[k] + s * s * pts.phi_err[k] * pts.phi_err[k]);
    }
    result.fit = solve_nlls(pb, options);
    expect_converged(result.fit);
    pb.start = result.fit.params;
  }
  result.phi_c = phi_c;
  result.mu_c = result.fit.params[0];
  result.mu_F = result.fit.params[1];
  result.b_sqrt_K0 = result.fit.params[2];
  return result;
}

}  // namespace densus::analysis
