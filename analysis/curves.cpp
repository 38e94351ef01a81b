#include "analysis/curves.hpp"

#include <cmath>

#include "analysis/rheology.hpp"
#include "analysis/start_values.hpp"
#include "analysis/table.hpp"

namespace densus::analysis {
namespace {

std::string num(double v) { return format_number(v); }

void require_grid(const std::string& path, double lo, double hi, std::size_t n) {
  if (!(lo > 0.0) || !(hi > lo) || n < 2)
    throw TableError(path + ": bad curve grid [" + num(lo) + ", " + num(hi) + "] x " +
                     std::to_string(n));
}

}  // namespace

void write_curves_K(const std::string& path, const std::vector<std::string>& comments,
                    const RheologyConstants& c, double K_lo, double K_hi, std::size_t n) {
  require_grid(path, K_lo, K_hi, n);
  std::vector<std::vector<std::string>> rows;
  for (const double K : log_grid(K_lo, K_hi, n))
    rows.push_back({num(K), num(phi_of_K(c, K)), num(mu_of_K(c, K))});
  write_table(path, comments, {"K", "phi_fit", "mu_fit"}, rows);
}

void write_curves_phi(const std::string& path, const std::vector<std::string>& comments,
                      const RheologyConstants& c, const MuOfPhiFit& direct,
                      const DivergenceFit& f_tau, const DivergenceFit& f_p, double phi_lo,
                      std::size_t n) {
  const double gap_hi = c.phi_c - phi_lo;
  require_grid(path, gap_hi * 1e-3, gap_hi, n);
  const auto power_law = [](const DivergenceFit& f, double phi) {
    const double gap = f.phi_c - phi;
    return gap > 0.0 ? f.A * std::pow(gap, -f.n) : std::nan("");
  };
  std::vector<std::vector<std::string>> rows;
  const std::vector<double> gaps = log_grid(gap_hi * 1e-3, gap_hi, n);
  for (auto it = gaps.rbegin(); it != gaps.rend(); ++it) {  // increasing phi
    const double phi = c.phi_c - *it;
    const double K = K_of_phi(c, phi);
    rows.push_back({num(phi), num(mu_of_phi(c, phi)),
                    num(mu_of_phi(direct.phi_c, direct.mu_c, direct.mu_F, direct.b_sqrt_K0, phi)),
                    num(power_law(f_tau, phi)), num(power_law(f_p, phi)), num(mu_of_K(c, K) / K),
                    num(1.0 / K)});
  }
  write_table(path, comments,
              {"phi", "mu_eq8", "mu_eq8_direct", "f_tau", "f_p", "f_tau_eq67", "f_p_eq67"}, rows);
}

void write_points_K(const std::string& path, const std::vector<std::string>& comments,
                    const FlowPoints& p, const MasterCurveFit& global) {
  const std::vector<double> K = control_numbers(global, p);
  const std::vector<double>& r = global.fit.residuals;
  const std::size_t n = p.size();
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < n; ++k)
    rows.push_back({num(p.I_over_J[k]), num(p.I[k]), num(p.J[k]), num(K[k]), num(p.phi[k]),
                    num(p.phi_err[k]), num(p.mu[k]), num(p.mu_err[k]), num(p.mu[k] / K[k]),
                    num(p.mu_err[k] / K[k]), num(1.0 / K[k]), num(r[k]), num(r[n + k])});
  write_table(path, comments,
              {"I_over_J", "I", "J", "K", "phi", "phi_err", "mu", "mu_err", "f_tau", "f_tau_err",
               "f_p", "r_phi", "r_mu"},
              rows);
}

void write_curves_dissipation(const std::string& path, const std::vector<std::string>& comments,
                              const std::vector<DissipationFractionFit>& fits, double alpha,
                              double K_star, double St_lo, double St_hi, std::size_t n) {
  require_grid(path, St_lo, St_hi, n);
  std::vector<std::string> header = {"St", "I_over_J"};
  for (const auto& f : fits) header.push_back(f.name + "_fit");
  std::vector<std::vector<std::string>> rows;
  for (const double St : log_grid(St_lo, St_hi, n)) {
    std::vector<std::string> row = {num(St), num(std::sqrt(St * (1.0 + alpha * St) / K_star))};
    for (const auto& f : fits) row.push_back(num(f.c / (1.0 + f.alpha * St)));
    rows.push_back(row);
  }
  write_table(path, comments, header, rows);
}

}  // namespace densus::analysis
