// densus_fit: the analysis stage of PRL 109, 118305 on the engine's points table.
//
//   densus_fit --points points.tsv --out DIR [options]
//
// Writes to DIR (all TSV, see analysis/results_tables.hpp and analysis/curves.hpp):
//   constants.tsv        name value stderr: alpha phi_c b mu_c mu_F sqrt_K0, fit diagnostics,
//                        the direct Eq. 8 fit (eq8_*) and the divergences (f_tau_*, f_p_*)
//   correlation.tsv      correlation matrix of the six constants
//   constants.h5         constants.tsv and the correlation matrix as HDF5 (results_tables.hpp)
//   collapse.tsv         the collapse test (analysis/collapse.hpp), name value
//   collapse_families.tsv  per-family residuals about the master curves
//   curves_K.tsv         K, phi_fit, mu_fit on a log grid (Fig. 3a,b)
//   curves_phi.tsv       phi, mu_eq8, mu_eq8_direct, f_tau, f_p, ... (Figs. 2, 3c)
//   points_K.tsv         the points in the fitted K, with f_tau, f_p and residuals
//   dissipation.tsv, curves_dissipation.tsv   with --dissipation (Fig. 1)
// and prints a summary. Exit status: 0 on success, 1 on a fit or input error, 2 on a usage
// error, 3 if --require-collapse is given and the collapse test fails.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "analysis/collapse.hpp"
#include "analysis/curves.hpp"
#include "analysis/dissipation_fit.hpp"
#include "analysis/divergence_fit.hpp"
#include "analysis/global_fit.hpp"
#include "analysis/mu_of_phi_fit.hpp"
#include "analysis/results_tables.hpp"
#include "analysis/table.hpp"
#include "engine/version.hpp"

namespace da = densus::analysis;

namespace {

const char* const version = densus::git_version();

const char* const usage =
    "usage: densus_fit --points FILE --out DIR [options]\n"
    "  --points FILE            points table (columns I_over_J I J phi phi_err mu mu_err;\n"
    "                           with densus_export's replicate_of column (or else an\n"
    "                           inertial_number column, the imposed I), the replicate seeds\n"
    "                           of a point are merged into one: flow_points.hpp)\n"
    "  --out DIR                output directory (created if missing)\n"
    "  --dissipation FILE       table of dissipation fractions (columns I J NAME NAME_err)\n"
    "  --fraction NAME          a fraction column to fit (repeatable; needs --dissipation)\n"
    "  --dissipation-alpha fixed|free   alpha of Fig. 1's law (default fixed: global fit)\n"
    "  --divergence-phi-c fixed|free    phi_c of the f_tau, f_p power laws (default fixed)\n"
    "  --covariance-scaling above_one|always|never   (default above_one, see nlls.hpp)\n"
    "  --max-spread X, --max-chi2-red X, --max-ratio X, --bin-width X   collapse criterion\n"
    "  --require-collapse       exit with status 3 if the collapse test fails\n"
    "  --max-imbalance X        leave out points whose band pressure is off the wall's load\n"
    "                           by more than X (relative; default 0.1; flow_points.hpp)\n"
    "  --keep-unbalanced        keep those points in the fits (still reported)\n"
    "  --max-K X                fit Eqs. 6-7 (and all else) only where K = J + alpha I^2 <= X,\n"
    "                           alpha the fit's own: the range is re-selected with each new\n"
    "                           alpha until it settles (default: every point)\n";

struct Options {
  std::string points, out, dissipation;
  std::vector<std::string> fractions;
  bool dissipation_alpha_free = false, divergence_phi_c_free = false, require_collapse = false;
  double max_imbalance = da::kPressureImbalance;
  bool keep_unbalanced = false;
  double max_K = 0.0;  ///< 0: no range
  da::NllsOptions nlls;
  da::CollapseCriterion criterion;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

bool fixed_or_free(const std::string& flag, const std::string& v) {
  if (v != "fixed" && v != "free") throw UsageError(flag + " takes fixed or free, not '" + v + "'");
  return v == "free";
}

double number_arg(const std::string& flag, const std::string& v) {
  double x = 0.0;
  if (!da::parse_finite_double(v, x) || !(x > 0.0))
    throw UsageError(flag + " takes a positive number, not '" + v + "'");
  return x;
}

Options parse_options(int argc, char** argv) {
  Options o;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (flag == "--help" || flag == "-h") throw UsageError("");
    if (flag == "--require-collapse") {
      o.require_collapse = true;
      continue;
    }
    if (flag == "--keep-unbalanced") {
      o.keep_unbalanced = true;
      continue;
    }
    if (i + 1 >= args.size()) throw UsageError(flag + " needs a value (or is unknown)");
    const std::string& v = args[++i];
    if (flag == "--points")
      o.points = v;
    else if (flag == "--out")
      o.out = v;
    else if (flag == "--dissipation")
      o.dissipation = v;
    else if (flag == "--fraction")
      o.fractions.push_back(v);
    else if (flag == "--dissipation-alpha")
      o.dissipation_alpha_free = fixed_or_free(flag, v);
    else if (flag == "--divergence-phi-c")
      o.divergence_phi_c_free = fixed_or_free(flag, v);
    else if (flag == "--max-imbalance")
      o.max_imbalance = number_arg(flag, v);
    else if (flag == "--max-K")
      o.max_K = number_arg(flag, v);
    else if (flag == "--max-spread")
      o.criterion.max_spread_chi2_red = number_arg(flag, v);
    else if (flag == "--max-chi2-red")
      o.criterion.max_chi2_red = number_arg(flag, v);
    else if (flag == "--max-ratio")
      o.criterion.max_ratio_to_alternatives = number_arg(flag, v);
    else if (flag == "--bin-width")
      o.criterion.bin_width_decades = number_arg(flag, v);
    else if (flag == "--covariance-scaling") {
      const std::map<std::string, da::CovarianceScaling> m = {
          {"above_one", da::CovarianceScaling::when_chi2_red_above_one},
          {"always", da::CovarianceScaling::always},
          {"never", da::CovarianceScaling::never}};
      if (!m.count(v)) throw UsageError(flag + " takes above_one, always or never");
      o.nlls.scaling = m.at(v);
    } else
      throw UsageError("unknown option " + flag);
  }
  if (o.points.empty() || o.out.empty()) throw UsageError("--points and --out are required");
  if (o.dissipation.empty() != o.fractions.empty())
    throw UsageError("--dissipation and --fraction go together");
  return o;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// Prints the fitted values and chi2_red; counts and scales stay in the tables.
void print_rows(const std::vector<da::NamedValue>& rows) {
  for (const auto& r : rows) {
    if (ends_with(r.name, "chi2") || ends_with(r.name, "dof") || ends_with(r.name, "n_data") ||
        ends_with(r.name, "covariance_scale"))
      continue;
    std::printf("  %-26s %14.6g  +- %.3g\n", r.name.c_str(), r.value, r.error);
  }
}

/// Fig. 1: the fits of the dissipation fractions, and the figure's fixed phi.
struct DissipationResults {
  std::vector<da::DissipationFractionFit> fits;
  std::vector<da::NamedValue> rows;
  double K_star = 0.0, St_lo = 0.0, St_hi = 0.0;
};

DissipationResults fit_dissipation(const Options& o, double alpha_global) {
  const da::Table t = da::Table::read(o.dissipation);
  const std::vector<double> I = t.numeric_column("I"), J = t.numeric_column("J");
  DissipationResults d;
  for (const auto& name : o.fractions) {
    const std::vector<double> fraction = t.numeric_column(name);
    const std::vector<double> fraction_err = t.numeric_column(name + "_err");
    d.fits.push_back(da::fit_dissipation_fraction(name, I, J, fraction, fraction_err, alpha_global,
                                                  o.dissipation_alpha_free, o.nlls));
    const auto r = da::dissipation_rows(d.fits.back());
    d.rows.insert(d.rows.end(), r.begin(), r.end());
  }
  // The figure's fixed phi: the geometric mean K of the points, with the global alpha.
  double log_K = 0.0;
  d.St_lo = INFINITY;
  for (std::size_t k = 0; k < I.size(); ++k) {
    log_K += std::log(da::K_number(alpha_global, I[k], J[k]));
    d.St_lo = std::min(d.St_lo, I[k] * I[k] / J[k]);
    d.St_hi = std::max(d.St_hi, I[k] * I[k] / J[k]);
  }
  d.K_star = std::exp(log_K / static_cast<double>(I.size()));
  return d;
}

void write_dissipation(const Options& o, const DissipationResults& d, double alpha_global,
                       const std::vector<std::string>& notes) {
  da::write_named_values(o.out + "/dissipation.tsv", notes, d.rows);
  std::vector<std::string> curve_notes = notes;
  curve_notes.push_back("I_over_J at fixed K = " + da::format_number(d.K_star) +
                        " (geometric mean K of the points, global alpha)");
  da::write_curves_dissipation(o.out + "/curves_dissipation.tsv", curve_notes, d.fits, alpha_global,
                               d.K_star, d.St_lo / 3.0, d.St_hi * 3.0, 200);
}

/// The tables this program writes; stale copies from an earlier run are removed first, so that
/// a failed run cannot leave old results that look like new ones.
const char* const output_tables[] = {
    "constants.tsv",   "constants.h5",          "correlation.tsv", "collapse.tsv",
    "collapse_families.tsv", "curves_K.tsv",    "curves_phi.tsv",  "points_K.tsv",
    "dissipation.tsv", "curves_dissipation.tsv"};

int run(const Options& o) {
  for (const char* name : output_tables) std::filesystem::remove(o.out + "/" + name);
  std::vector<std::string> notes = {std::string("densus_fit ") + version + " from " + o.points};
  da::FlowPoints points = da::read_flow_points(o.points);
  // Seeds merged first: the balance test then reads the mean band pressure of a point.
  for (const std::string& m : da::merge_replicates(points)) {
    std::fprintf(stderr, "densus_fit: %s\n", m.c_str());
    notes.push_back(m);
  }
  for (const std::string& m : da::unbalanced_points(points, o.max_imbalance, o.keep_unbalanced)) {
    std::fprintf(stderr, "densus_fit: %s\n", m.c_str());
    notes.push_back(m);
  }
  if (o.max_K > 0.0) {
    for (const std::string& m : da::keep_fitted_K_range(points, o.max_K, o.nlls)) {
      std::fprintf(stderr, "densus_fit: %s\n", m.c_str());
      notes.push_back(m);
    }
  }
  const std::size_t n_families = da::group_families(points.I_over_J).size();
  std::printf("densus_fit: %zu points in %zu I/J families from %s\n", points.size(), n_families,
              o.points.c_str());

  const da::MasterCurveFit global = da::fit_master_curves(points, da::Scaling::K, o.nlls);
  const da::RheologyConstants& c = global.constants;
  const da::CollapseReport collapse = da::test_collapse(points, global, o.criterion, o.nlls);
  const da::MuOfPhiFit eq8 = da::fit_mu_of_phi(points, c, o.nlls);
  const da::DivergenceFit f_tau = da::fit_divergence(points, c.alpha, da::StressFunction::f_tau,
                                                     c.phi_c, o.divergence_phi_c_free, o.nlls);
  const da::DivergenceFit f_p = da::fit_divergence(points, c.alpha, da::StressFunction::f_p,
                                                   c.phi_c, o.divergence_phi_c_free, o.nlls);

  // Every fit runs before any table is written: an error leaves no partial results.
  const DissipationResults dissipation =
      o.dissipation.empty() ? DissipationResults{} : fit_dissipation(o, c.alpha);

  std::filesystem::create_directories(o.out);
  std::vector<da::NamedValue> rows = da::constants_rows(global);
  for (const auto& more :
       {da::mu_of_phi_rows(eq8), da::divergence_rows(f_tau), da::divergence_rows(f_p)})
    rows.insert(rows.end(), more.begin(), more.end());
  da::write_named_values(o.out + "/constants.tsv", notes, rows);
  da::write_correlation(o.out + "/correlation.tsv", notes, global.fit);
  da::write_constants_h5(o.out + "/constants.h5", notes, rows, global.fit);
  da::write_collapse(o.out + "/collapse.tsv", notes, collapse);
  da::write_collapse_families(o.out + "/collapse_families.tsv", notes, collapse);
  da::write_points_K(o.out + "/points_K.tsv", notes, points, global);

  const std::vector<double> K = da::control_numbers(global, points);
  const auto [K_lo, K_hi] = std::minmax_element(K.begin(), K.end());
  da::write_curves_K(o.out + "/curves_K.tsv", notes, c, *K_lo / 3.0, *K_hi * 3.0, 200);
  const double phi_lo = *std::min_element(points.phi.begin(), points.phi.end());
  da::write_curves_phi(o.out + "/curves_phi.tsv", notes, c, eq8, f_tau, f_p,
                       c.phi_c - 1.2 * (c.phi_c - phi_lo), 200);

  std::printf("Global fit of Eqs. 6-7, K = J + alpha I^2 (%s, %zu iterations):\n",
              global.fit.status.c_str(), global.fit.iterations);
  print_rows(rows);
  std::printf("Collapse test: %s\n", collapse.verdict.c_str());
  if (!o.dissipation.empty()) {
    write_dissipation(o, dissipation, c.alpha, notes);
    std::printf("Fig. 1, dissipation fractions c J/(J + alpha I^2) (alpha %s):\n",
                o.dissipation_alpha_free ? "free" : "fixed at the global fit");
    print_rows(dissipation.rows);
  }
  std::printf("Tables written to %s\n", o.out.c_str());
  return o.require_collapse && !collapse.pass ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parse_options(argc, argv);
  } catch (const UsageError& e) {
    if (*e.what()) std::fprintf(stderr, "densus_fit: %s\n", e.what());
    std::fputs(usage, *e.what() ? stderr : stdout);
    return *e.what() ? 2 : 0;
  }
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "densus_fit: error: %s\n", e.what());
    return 1;
  }
}
