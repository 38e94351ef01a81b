#include "analysis/restitution_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "analysis/flow_points.hpp"

namespace densus::analysis {

namespace {
/// x to `digits` significant digits, for messages.
std::string short_number(double x, int digits = 2) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}
}  // namespace

std::vector<RestitutionComparison> compare_restitutions(const Table& t,
                                                        const RestitutionCriteria& c) {
  const auto I_over_J = t.numeric_column("I_over_J"), imposed = t.numeric_column("inertial_number"),
             e = t.numeric_column("restitution"), phi = t.numeric_column("phi"),
             phi_err = t.numeric_column("phi_err"), mu = t.numeric_column("mu"),
             mu_err = t.numeric_column("mu_err");
  const std::vector<double> n =
      t.has_column("n_grains") ? t.numeric_column("n_grains") : std::vector<double>(t.rows(), 0.0);
  const std::vector<double> contacts = t.has_column("contacts")
                                           ? t.numeric_column("contacts")
                                           : std::vector<double>(t.rows(), std::nan(""));
  const bool balance = t.has_column("pressure") && t.has_column("wall_pressure");
  const std::vector<double> P = balance ? t.numeric_column("pressure") : std::vector<double>{},
                            P_wall =
                                balance ? t.numeric_column("wall_pressure") : std::vector<double>{};

  std::vector<RestitutionComparison> points;  // in order of first appearance
  for (std::size_t r = 0; r < t.rows(); ++r) {
    auto p = std::find_if(points.begin(), points.end(), [&](const RestitutionComparison& q) {
      return same_control_number(q.I_over_J, I_over_J[r]) &&
             same_control_number(q.imposed_I, imposed[r]) && same_control_number(q.n_grains, n[r]);
    });
    if (p == points.end()) {
      p = points.insert(points.end(), RestitutionComparison{});
      p->I_over_J = I_over_J[r], p->imposed_I = imposed[r], p->n_grains = n[r];
    }
    for (std::size_t q : p->rows)
      if (same_control_number(e[q], e[r]))
        throw std::invalid_argument(t.source() + ":" + std::to_string(t.line_of_row(q)) + "," +
                                    std::to_string(t.line_of_row(r)) +
                                    ": two rows of one point (I/J = " + format_number(I_over_J[r]) +
                                    ", I = " + format_number(imposed[r]) + ") at the same e = " +
                                    format_number(e[r]) + ": merge the replicates first");
    p->rows.push_back(r);
  }

  for (RestitutionComparison& p : points) {
    std::sort(p.rows.begin(), p.rows.end(),
              [&](std::size_t a, std::size_t b) { return e[a] < e[b]; });
    p.min_contacts = contacts[p.rows[0]];
    for (std::size_t r : p.rows) {
      p.e.push_back(e[r]);
      p.min_contacts = std::min(p.min_contacts, contacts[r]);
    }
    bool noisy = false, dependent = false;
    for (std::size_t i = 0; i < p.rows.size(); ++i)
      for (std::size_t j = i + 1; j < p.rows.size(); ++j) {
        const std::size_t a = p.rows[i], b = p.rows[j];
        const double s_phi = std::hypot(phi_err[a], phi_err[b]),
                     s_mu = std::hypot(mu_err[a], mu_err[b]);
        const double dphi = std::abs(phi[a] - phi[b]), dmu = std::abs(mu[a] - mu[b]);
        p.max_dphi = std::max(p.max_dphi, dphi);
        p.max_dmu = std::max(p.max_dmu, dmu);
        p.max_dphi_sigma = std::max(p.max_dphi_sigma, dphi / s_phi);
        p.max_dmu_sigma = std::max(p.max_dmu_sigma, dmu / s_mu);
        noisy = noisy || s_phi > c.phi_resolution || s_mu > c.mu_resolution;
        dependent = dependent || (dphi > c.z * s_phi && dphi > c.phi_unresolved) ||
                    (dmu > c.z * s_mu && dmu > c.mu_unresolved);
      }
    std::string unsteady;
    if (balance)
      for (std::size_t r : p.rows)
        if (!pressure_balanced(P[r], P_wall[r], c.max_imbalance))
          unsteady += (unsteady.empty() ? "" : ", ") +
                      ("e = " + format_number(e[r]) + " (band P " +
                       short_number(P[r] / P_wall[r], 3) + " of the load)");
    if (p.rows.size() < 2)
      p.verdict = "undecided: one restitution only";
    else if (!unsteady.empty())
      p.verdict = "not steady at " + unsteady;
    else if (noisy)
      p.verdict = "undecided: combined errors above the resolution (phi " +
                  format_number(c.phi_resolution) + ", mu " + format_number(c.mu_resolution) + ")";
    else if (dependent)
      p.verdict = "depends on e: |d phi| = " + short_number(p.max_dphi) + " (" +
                  short_number(p.max_dphi_sigma) + " sigma), |d mu| = " + short_number(p.max_dmu) +
                  " (" + short_number(p.max_dmu_sigma) + " sigma)";
    else
      p.independent = true, p.verdict = "independent";
  }
  return points;
}

}  // namespace densus::analysis
