#include "analysis/results_tables.hpp"

#include <cmath>

#include "analysis/table.hpp"
#include "engine/io/h5.hpp"

namespace densus::analysis {
namespace {

void add_diagnostics(std::vector<NamedValue>& rows, const NllsResult& fit,
                     const std::string& prefix) {
  const double dof = static_cast<double>(fit.dof);
  rows.push_back({prefix + "chi2", fit.chi2, 0.0});
  rows.push_back({prefix + "dof", dof, 0.0});
  rows.push_back({prefix + "chi2_red", fit.chi2_red, std::sqrt(2.0 / dof)});
  rows.push_back({prefix + "n_data", static_cast<double>(fit.n_data), 0.0});
  rows.push_back({prefix + "covariance_scale", fit.covariance_scale, 0.0});
}

std::vector<std::string> named_value_fields(const NamedValue& v) {
  return {v.name, format_number(v.value), format_number(v.error)};
}

}  // namespace

std::vector<NamedValue> fit_rows(const NllsResult& fit, const std::string& prefix) {
  std::vector<NamedValue> rows;
  for (std::size_t i = 0; i < fit.params.size(); ++i)
    rows.push_back({prefix + fit.names[i], fit.params[i], fit.stderrs[i]});
  add_diagnostics(rows, fit, prefix);
  return rows;
}

std::vector<NamedValue> constants_rows(const MasterCurveFit& global) {
  if (global.scaling != Scaling::K)
    throw FitError("constants table: the global fit must be the fit in K");
  std::vector<NamedValue> rows;
  for (const auto& name : rheology_constant_names())
    rows.push_back({name, global.fit.value(name), global.fit.stderr_of(name)});
  add_diagnostics(rows, global.fit, "");
  rows.push_back({"n_points", static_cast<double>(global.fit.n_data / 2), 0.0});
  return rows;
}

std::vector<NamedValue> mu_of_phi_rows(const MuOfPhiFit& fit) {
  std::vector<NamedValue> rows = {{"eq8_phi_c_fixed", fit.phi_c, 0.0}};
  const std::vector<NamedValue> fitted = fit_rows(fit.fit, "eq8_");
  rows.insert(rows.end(), fitted.begin(), fitted.end());
  return rows;
}

std::vector<NamedValue> divergence_rows(const DivergenceFit& fit) {
  const std::string p = std::string(stress_function_name(fit.function)) + "_";
  std::vector<NamedValue> rows = {
      {p + "A", fit.A, fit.A_err},
      {p + "n", fit.n, fit.n_err},
      {p + (fit.phi_c_free ? "phi_c" : "phi_c_fixed"), fit.phi_c, fit.phi_c_err}};
  add_diagnostics(rows, fit.fit, p);
  return rows;
}

std::vector<NamedValue> dissipation_rows(const DissipationFractionFit& fit) {
  const std::string p = fit.name + "_";
  std::vector<NamedValue> rows = {
      {p + "c", fit.c, fit.c_err},
      {p + (fit.alpha_free ? "alpha" : "alpha_fixed"), fit.alpha, fit.alpha_err}};
  add_diagnostics(rows, fit.fit, p);
  return rows;
}

void write_named_values(const std::string& path, const std::vector<std::string>& comments,
                        const std::vector<NamedValue>& rows) {
  std::vector<std::vector<std::string>> fields;
  for (const auto& r : rows) fields.push_back(named_value_fields(r));
  write_table(path, comments, {"name", "value", "stderr"}, fields);
}

void write_correlation(const std::string& path, const std::vector<std::string>& comments,
                       const NllsResult& fit) {
  std::vector<std::string> header = {"name"};
  header.insert(header.end(), fit.names.begin(), fit.names.end());
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < fit.names.size(); ++i) {
    std::vector<std::string> row = {fit.names[i]};
    for (std::size_t j = 0; j < fit.names.size(); ++j)
      row.push_back(format_number(fit.correlation(i, j)));
    rows.push_back(row);
  }
  write_table(path, comments, header, rows);
}

void write_constants_h5(const std::string& path, const std::vector<std::string>& comments,
                        const std::vector<NamedValue>& rows, const NllsResult& fit) {
  H5Writer h5(path);
  std::string notes;
  for (const std::string& c : comments) notes += c + "\n";
  h5.attr("/", "notes", notes);
  for (const NamedValue& r : rows) {
    h5.attr("constants/" + r.name, "value", r.value);
    h5.attr("constants/" + r.name, "stderr", r.error);
  }
  const std::size_t n = fit.names.size();
  std::vector<double> c(n * n);
  std::string names;
  for (std::size_t i = 0; i < n; ++i) {
    names += (i ? " " : "") + fit.names[i];
    for (std::size_t j = 0; j < n; ++j) c[i * n + j] = fit.correlation(i, j);
  }
  h5.dataset("correlation", c, n, n);
  h5.attr("correlation", "names", names);
  h5.commit();
}

void write_collapse(const std::string& path, const std::vector<std::string>& comments,
                    const CollapseReport& r) {
  const auto d = [](std::size_t v) { return static_cast<double>(v); };
  const std::vector<std::pair<std::string, double>> values = {
      {"pass", r.pass ? 1.0 : 0.0},
      {"chi2_red_K", r.chi2_red_K},
      {"chi2_red_J_only", r.chi2_red_J},
      {"chi2_red_I_only", r.chi2_red_I},
      {"dof_K", d(r.dof_K)},
      {"dof_J_only", d(r.dof_J)},
      {"dof_I_only", d(r.dof_I)},
      {"spread_chi2", r.spread_chi2},
      {"spread_dof", d(r.spread_dof)},
      {"spread_chi2_red", r.spread_chi2_red},
      {"n_families", d(r.families.size())},
      {"max_spread_chi2_red", r.criterion.max_spread_chi2_red},
      {"max_chi2_red", r.criterion.max_chi2_red},
      {"max_ratio_to_alternatives", r.criterion.max_ratio_to_alternatives},
      {"bin_width_decades", r.criterion.bin_width_decades},
      {"alpha_phi_only", r.alpha_phi},
      {"alpha_phi_only_err", r.alpha_phi_err},
      {"chi2_red_phi_only", r.chi2_red_phi},
      {"alpha_mu_only", r.alpha_mu},
      {"alpha_mu_only_err", r.alpha_mu_err},
      {"chi2_red_mu_only", r.chi2_red_mu},
      {"alpha_P", r.alpha_P},
      {"alpha_P_err", r.alpha_P_err},
      {"alpha_tau", r.alpha_tau},
      {"alpha_tau_err", r.alpha_tau_err},
      {"alpha_tau_over_P", r.alpha_ratio},
      {"alpha_tau_over_P_err", r.alpha_ratio_err},
      {"chi2_red_two_alphas", r.chi2_red_two_alphas}};
  std::vector<std::vector<std::string>> rows;
  for (const auto& [name, value] : values) rows.push_back({name, format_number(value)});
  std::vector<std::string> all_comments = comments;
  all_comments.push_back(r.verdict);
  if (!r.diagnostic_notes.empty())
    all_comments.push_back("diagnostic fits: " + r.diagnostic_notes);
  write_table(path, all_comments, {"name", "value"}, rows);
}

void write_collapse_families(const std::string& path, const std::vector<std::string>& comments,
                             const CollapseReport& r) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& f : r.families)
    rows.push_back({format_number(f.I_over_J), std::to_string(f.n), format_number(f.rms_phi),
                    format_number(f.rms_mu), format_number(f.mean_phi), format_number(f.mean_mu),
                    format_number(f.offset_phi), format_number(f.offset_mu)});
  write_table(path, comments, {"I_over_J", "n", "rms_phi", "rms_mu", "mean_phi", "mean_mu",
                                "offset_phi", "offset_mu"},
              rows);
}

}  // namespace densus::analysis
