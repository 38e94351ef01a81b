#include "analysis/collapse.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace densus::analysis {
namespace {

struct Spread {
  double chi2 = 0.0;
  std::size_t dof = 0;
};

/// Measure 2 of collapse.hpp for one observable: r[k] is point k's normalised residual.
Spread spread_at_equal_K(const std::vector<double>& log_K, const std::vector<double>& r,
                         const std::vector<std::size_t>& family_of, double bin_width) {
  const double lo = *std::min_element(log_K.begin(), log_K.end());
  // bin -> family -> (sum of residuals, count)
  std::map<long, std::map<std::size_t, std::pair<double, std::size_t>>> bins;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const long bin = static_cast<long>(std::floor((log_K[k] - lo) / bin_width));
    auto& cell = bins[bin][family_of[k]];
    cell.first += r[k];
    cell.second += 1;
  }
  Spread s;
  for (const auto& [bin, families] : bins) {
    if (families.size() < 2) continue;
    double sum = 0.0;
    std::size_t count = 0;
    for (const auto& [f, cell] : families) {
      sum += cell.first;
      count += cell.second;
    }
    const double mean = sum / static_cast<double>(count);
    for (const auto& [f, cell] : families) {
      const double d = cell.first / static_cast<double>(cell.second) - mean;
      s.chi2 += static_cast<double>(cell.second) * d * d;
    }
    s.dof += families.size() - 1;
  }
  return s;
}

}  // namespace

CollapseReport test_collapse(const FlowPoints& points, const MasterCurveFit& fit_K,
                             const CollapseCriterion& criterion, const NllsOptions& options) {
  if (fit_K.scaling != Scaling::K)
    throw FitError("collapse test: the reference fit must be the fit in K");
  const std::size_t n = points.size();
  if (fit_K.fit.residuals.size() != 2 * n)
    throw FitError("collapse test: the fit in K was made on other points");
  // The alternatives serve only through their chi2: a constant they leave undetermined (a
  // single-regime law that cannot bend where the data bend) is noted, not fatal.
  NllsOptions alternative = options;
  alternative.chi2_only = true;
  const MasterCurveFit fit_J = fit_master_curves(points, Scaling::J_only, alternative);
  const MasterCurveFit fit_I = fit_master_curves(points, Scaling::I_only, alternative);

  CollapseReport rep;
  rep.criterion = criterion;
  rep.chi2_red_K = fit_K.fit.chi2_red;
  rep.chi2_red_J = fit_J.fit.chi2_red;
  rep.chi2_red_I = fit_I.fit.chi2_red;
  rep.dof_K = fit_K.fit.dof;
  rep.dof_J = fit_J.fit.dof;
  rep.dof_I = fit_I.fit.dof;

  const std::vector<Family> families = group_families(points.I_over_J);
  std::vector<std::size_t> family_of(n);
  for (std::size_t f = 0; f < families.size(); ++f)
    for (const std::size_t k : families[f].rows) family_of[k] = f;

  const std::vector<double>& res = fit_K.fit.residuals;
  const std::vector<double> r_phi(res.begin(), res.begin() + static_cast<long>(n));
  const std::vector<double> r_mu(res.begin() + static_cast<long>(n), res.end());
  std::vector<double> log_K = control_numbers(fit_K, points);
  for (double& v : log_K) v = std::log10(v);

  const Spread s_phi = spread_at_equal_K(log_K, r_phi, family_of, criterion.bin_width_decades);
  const Spread s_mu = spread_at_equal_K(log_K, r_mu, family_of, criterion.bin_width_decades);
  rep.spread_chi2 = s_phi.chi2 + s_mu.chi2;
  rep.spread_dof = s_phi.dof + s_mu.dof;
  rep.spread_chi2_red =
      rep.spread_dof > 0 ? rep.spread_chi2 / static_cast<double>(rep.spread_dof) : 0.0;

  for (const Family& fam : families) {
    FamilyResiduals fr;
    fr.I_over_J = fam.I_over_J;
    fr.n = fam.rows.size();
    for (const std::size_t k : fam.rows) {
      fr.rms_phi += r_phi[k] * r_phi[k];
      fr.rms_mu += r_mu[k] * r_mu[k];
      fr.mean_phi += r_phi[k];
      fr.mean_mu += r_mu[k];
      fr.offset_phi -= r_phi[k] * points.phi_err[k];  // r = (model - data)/err
      fr.offset_mu -= r_mu[k] * points.mu_err[k];
    }
    const double m = static_cast<double>(fr.n);
    fr.rms_phi = std::sqrt(fr.rms_phi / m);
    fr.rms_mu = std::sqrt(fr.rms_mu / m);
    fr.mean_phi /= m;
    fr.mean_mu /= m;
    fr.offset_phi /= m;
    fr.offset_mu /= m;
    rep.families.push_back(fr);
  }

  // Measures 4 and 5: a fit that fails leaves NaN and a note.
  const auto note = [&rep](const std::exception& e) {
    rep.diagnostic_notes += std::string(rep.diagnostic_notes.empty() ? "" : "; ") + e.what();
  };
  const auto one_law = [&](OneLaw law, double& alpha, double& err, double& chi2_red) {
    try {
      const NllsResult one = fit_one_law(points, law, fit_K.constants, options);
      alpha = one.value("alpha");
      err = one.stderr_of("alpha");
      chi2_red = one.chi2_red;
    } catch (const std::exception& e) {
      note(e);
    }
  };
  one_law(OneLaw::phi, rep.alpha_phi, rep.alpha_phi_err, rep.chi2_red_phi);
  one_law(OneLaw::mu, rep.alpha_mu, rep.alpha_mu_err, rep.chi2_red_mu);
  try {  // measure 5
    const NllsResult two = fit_two_alphas(points, fit_K.constants, options);
    rep.alpha_P = two.value("alpha_P");
    rep.alpha_P_err = two.stderr_of("alpha_P");
    rep.alpha_tau = two.value("alpha_tau");
    rep.alpha_tau_err = two.stderr_of("alpha_tau");
    rep.alpha_ratio = rep.alpha_tau / rep.alpha_P;
    // Error of the ratio to first order: relative variances minus twice the covariance term.
    const double rP = rep.alpha_P_err / rep.alpha_P, rt = rep.alpha_tau_err / rep.alpha_tau;
    const double rho = two.correlation(two.index("alpha_P"), two.index("alpha_tau"));
    rep.alpha_ratio_err =
        std::abs(rep.alpha_ratio) * std::sqrt(std::max(0.0, rP * rP + rt * rt - 2 * rho * rP * rt));
    rep.chi2_red_two_alphas = two.chi2_red;
  } catch (const std::exception& e) {
    note(e);
  }

  const bool spread_ok = rep.spread_dof > 0 && rep.spread_chi2_red <= criterion.max_spread_chi2_red;
  const bool fit_ok = rep.chi2_red_K <= criterion.max_chi2_red;
  const double best_alternative = std::min(rep.chi2_red_J, rep.chi2_red_I);
  const bool better_ok = rep.chi2_red_K <= criterion.max_ratio_to_alternatives * best_alternative;
  rep.pass = spread_ok && fit_ok && better_ok;

  std::ostringstream v;
  v << (rep.pass ? "PASS" : "FAIL")
    << ": (a) spread between families at equal K chi2_red = " << rep.spread_chi2_red << " over "
    << rep.spread_dof << " dof " << (rep.spread_dof == 0 ? "(no K bin holds two families) " : "")
    << (spread_ok ? "<= " : "NOT <= ") << criterion.max_spread_chi2_red
    << "; (b) chi2_red(K) = " << rep.chi2_red_K << (fit_ok ? " <= " : " NOT <= ")
    << criterion.max_chi2_red << "; (c) chi2_red(K) / min(chi2_red(J) = " << rep.chi2_red_J
    << ", chi2_red(I) = " << rep.chi2_red_I << ") = " << rep.chi2_red_K / best_alternative
    << (better_ok ? " <= " : " NOT <= ") << criterion.max_ratio_to_alternatives;
  for (const MasterCurveFit* alt : {&fit_J, &fit_I}) {
    if (!alt->fit.converged) v << "; " << scaling_name(alt->scaling) << " fit not converged";
    for (const std::string& name : alt->fit.undetermined)
      v << "; " << scaling_name(alt->scaling) << " leaves " << name << " undetermined";
  }
  rep.verdict = v.str();
  return rep;
}

}  // namespace densus::analysis
