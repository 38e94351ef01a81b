#include "analysis/global_fit.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "analysis/start_values.hpp"
#include "analysis/table.hpp"

namespace densus::analysis {
namespace {

/// The laws' constants from a parameter vector laid out as in MasterCurveFit::fit.
RheologyConstants unpack(Scaling s, std::span<const double> p) {
  const std::size_t o = s == Scaling::K ? 1 : 0;
  RheologyConstants c;
  c.alpha = s == Scaling::K ? p[0] : s == Scaling::J_only ? 0.0 : 1.0;
  c.phi_c = p[o + 0];
  c.b = p[o + 1];
  c.mu_c = p[o + 2];
  c.mu_F = p[o + 3];
  c.sqrt_K0 = p[o + 4];
  return c;
}

double control_number(Scaling s, double alpha, double I, double J) {
  switch (s) {
    case Scaling::K:
      return K_number(alpha, I, J);
    case Scaling::J_only:
      return J;
    case Scaling::I_only:
      return I * I;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// The data of a joint fit: [phi of every point, mu of every point], with their errors.
void set_phi_and_mu_data(NllsProblem& pb, const FlowPoints& pts) {
  pb.y = pts.phi;
  pb.y.insert(pb.y.end(), pts.mu.begin(), pts.mu.end());
  pb.sigma = pts.phi_err;
  pb.sigma.insert(pb.sigma.end(), pts.mu_err.begin(), pts.mu_err.end());
}

}  // namespace

const char* scaling_name(Scaling s) {
  switch (s) {
    case Scaling::K:
      return "K";
    case Scaling::J_only:
      return "J_only";
    case Scaling::I_only:
      return "I_only";
  }
  return "?";
}

double MasterCurveFit::control_number(double I, double J) const {
  return analysis::control_number(scaling, constants.alpha, I, J);
}

std::vector<double> control_numbers(const MasterCurveFit& fit, const FlowPoints& points) {
  std::vector<double> K(points.size());
  for (std::size_t k = 0; k < K.size(); ++k) K[k] = fit.control_number(points.I[k], points.J[k]);
  return K;
}

MasterCurveFit fit_master_curves(const FlowPoints& pts, Scaling scaling,
                                 const NllsOptions& options) {
  const std::string what = std::string("fit of Eqs. 6-7 against ") + scaling_name(scaling);
  check_flow_points(pts, what);
  const std::size_t n = pts.size();
  const std::size_t n_params = scaling == Scaling::K ? 6 : 5;
  if (2 * n <= n_params)
    throw FitError(what + ": too few points: " + std::to_string(n) + " points (" +
                   std::to_string(2 * n) + " values of phi and mu) for " +
                   std::to_string(n_params) + " parameters");

  // Starting values from the data: alpha by the profile scan, then phi_c, b by linear
  // regression and mu_c, mu_F, sqrt_K0 by their own scan at that alpha.
  const double alpha0 = scaling == Scaling::K
                            ? start_alpha(pts.I, pts.J, pts.phi, pts.phi_err, pts.mu, pts.mu_err)
                            : 0.0;
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k)
    x[k] = std::sqrt(control_number(scaling, alpha0, pts.I[k], pts.J[k]));
  const PhiLawStart phi0 = start_phi_law(x, pts.phi, pts.phi_err);
  const MuLawStart mu0 = start_mu_law(x, pts.mu, pts.mu_err);

  NllsProblem pb;
  pb.what = what;
  pb.names = {"phi_c", "b", "mu_c", "mu_F", "sqrt_K0"};
  pb.start = {phi0.phi_c, phi0.b, mu0.mu_c, mu0.mu_F, mu0.sqrt_K0};
  if (scaling == Scaling::K) {
    pb.names.insert(pb.names.begin(), "alpha");
    pb.start.insert(pb.start.begin(), alpha0);
  }
  set_phi_and_mu_data(pb, pts);
  pb.model = [&pts, scaling, n](std::span<const double> p, std::span<double> out) {
    const RheologyConstants c = unpack(scaling, p);
    for (std::size_t k = 0; k < n; ++k) {
      const double K = control_number(scaling, c.alpha, pts.I[k], pts.J[k]);
      // K <= 0 (a trial alpha < -J/I^2) has no meaning: NaN makes GSL reject the step.
      const bool ok = K > 0.0;
      out[k] = ok ? phi_of_K(c, K) : std::numeric_limits<double>::quiet_NaN();
      out[n + k] = ok ? mu_of_K(c, K) : std::numeric_limits<double>::quiet_NaN();
    }
  };

  MasterCurveFit result;
  result.scaling = scaling;
  result.fit = solve_nlls(pb, options);
  if (!options.chi2_only) expect_converged(result.fit);
  result.constants = unpack(scaling, result.fit.params);
  return result;
}

NllsResult fit_one_law(const FlowPoints& pts, OneLaw law, const RheologyConstants& from,
                       const NllsOptions& options) {
  const bool phi = law == OneLaw::phi;
  const std::string what = std::string("fit of Eq. ") + (phi ? "6 (phi)" : "7 (mu)") +
                           " alone against K";
  check_flow_points(pts, what);
  const std::size_t n = pts.size();
  const std::size_t n_params = phi ? 3 : 4;
  if (n <= n_params)
    throw FitError(what + ": too few points: " + std::to_string(n) + " for " +
                   std::to_string(n_params) + " parameters");
  NllsProblem pb;
  pb.what = what;
  if (phi) {
    pb.names = {"alpha", "phi_c", "b"};
    pb.start = {from.alpha, from.phi_c, from.b};
  } else {
    pb.names = {"alpha", "mu_c", "mu_F", "sqrt_K0"};
    pb.start = {from.alpha, from.mu_c, from.mu_F, from.sqrt_K0};
  }
  pb.y = phi ? pts.phi : pts.mu;
  pb.sigma = phi ? pts.phi_err : pts.mu_err;
  pb.model = [&pts, phi, from, n](std::span<const double> p, std::span<double> out) {
    RheologyConstants c = from;
    c.alpha = p[0];
    if (phi) {
      c.phi_c = p[1];
      c.b = p[2];
    } else {
      c.mu_c = p[1];
      c.mu_F = p[2];
      c.sqrt_K0 = p[3];
    }
    for (std::size_t k = 0; k < n; ++k) {
      const double K = K_number(c.alpha, pts.I[k], pts.J[k]);
      out[k] = !(K > 0.0) ? std::numeric_limits<double>::quiet_NaN()
                          : phi ? phi_of_K(c, K) : mu_of_K(c, K);
    }
  };
  NllsResult fit = solve_nlls(pb, options);
  if (!options.chi2_only) expect_converged(fit);
  return fit;
}

NllsResult fit_two_alphas(const FlowPoints& pts, const RheologyConstants& from,
                          const NllsOptions& options) {
  const std::string what = "fit of Eqs. 6-7 with alpha_P and alpha_tau";
  check_flow_points(pts, what);
  const std::size_t n = pts.size();
  if (2 * n <= 7)
    throw FitError(what + ": too few points: " + std::to_string(n) + " for 7 parameters");
  NllsProblem pb;
  pb.what = what;
  pb.names = {"alpha_P", "alpha_tau", "phi_c", "b", "mu_c", "mu_F", "sqrt_K0"};
  pb.start = {from.alpha, from.alpha, from.phi_c, from.b, from.mu_c, from.mu_F, from.sqrt_K0};
  set_phi_and_mu_data(pb, pts);
  pb.model = [&pts, n](std::span<const double> p, std::span<double> out) {
    const RheologyConstants c{p[0], p[2], p[3], p[4], p[5], p[6]};
    for (std::size_t k = 0; k < n; ++k) {
      const double K_P = K_number(p[0], pts.I[k], pts.J[k]);
      const double K_tau = K_number(p[1], pts.I[k], pts.J[k]);
      const bool ok = K_P > 0.0 && K_tau > 0.0;
      out[k] = ok ? phi_of_K(c, K_P) : std::numeric_limits<double>::quiet_NaN();
      out[n + k] = ok ? mu_of_K(c, K_P) * K_tau / K_P : std::numeric_limits<double>::quiet_NaN();
    }
  };
  NllsResult fit = solve_nlls(pb, options);
  if (!options.chi2_only) expect_converged(fit);
  return fit;
}

namespace {
std::string significant(double x, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, x);
  return text;
}
}  // namespace

std::vector<std::string> keep_fitted_K_range(FlowPoints& points, double max_K,
                                             const NllsOptions& nlls) {
  const FlowPoints all = points;
  std::vector<bool> beyond(all.size(), false);
  double alpha = fit_master_curves(all, Scaling::K, nlls).constants.alpha;
  std::vector<std::string> rounds;
  for (int round = 1; round <= 20; ++round) {
    const std::vector<bool> next = beyond_K(all, alpha, max_K);
    rounds.push_back("range K <= " + format_number(max_K) + ", round " +
                     std::to_string(round) + ": alpha " + significant(alpha, 4));
    if (round > 1 && next == beyond) {
      points = all;
      std::vector<std::string> messages = points_beyond_K(points, alpha, max_K);
      messages.push_back(rounds.back() + ": the range has settled, " +
                         std::to_string(points.size()) + " of " + std::to_string(all.size()) +
                         " points in it");
      return messages;
    }
    beyond = next;
    FlowPoints kept = all;
    drop_rows(kept, beyond);
    alpha = fit_master_curves(kept, Scaling::K, nlls).constants.alpha;
  }
  std::string trail;
  for (const std::string& r : rounds) trail += "\n  " + r;
  throw std::runtime_error("fitted range K <= " + format_number(max_K) +
                           ": the range does not settle in 20 rounds:" + trail);
}

}  // namespace densus::analysis
