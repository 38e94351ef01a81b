#pragma once
// The tables the analysis writes and figures/tests read. Every table is TSV (table.hpp), with
// comment lines for provenance.
//  - constants table, columns `name value stderr`: the six constants under the row names
//    `alpha phi_c b mu_c mu_F sqrt_K0`, then fit diagnostics (chi2, dof, chi2_red with
//    stderr sqrt(2/dof), its expected scatter for a correct model; n_points;
//    covariance_scale) and the derived fits under prefixed names;
//  - correlation table: header `name` then the parameter names, one row per parameter;
//  - collapse table, columns `name value`, and its per-family table.
#include <string>
#include <vector>

#include "analysis/collapse.hpp"
#include "analysis/dissipation_fit.hpp"
#include "analysis/divergence_fit.hpp"
#include "analysis/global_fit.hpp"
#include "analysis/mu_of_phi_fit.hpp"
#include "analysis/nlls.hpp"

namespace densus::analysis {

/// One row of a `name value stderr` table.
struct NamedValue {
  std::string name;
  double value = 0.0;
  double error = 0.0;  ///< standard error (0 for counts and fixed values)
};

/// Rows for a fit's parameters (names prefixed by `prefix`) and its chi2, dof, chi2_red,
/// n_data, covariance_scale.
std::vector<NamedValue> fit_rows(const NllsResult& fit, const std::string& prefix);
/// The global fit: alpha phi_c b mu_c mu_F sqrt_K0, chi2, dof, chi2_red, n_points, ...
std::vector<NamedValue> constants_rows(const MasterCurveFit& global);
/// Eq. 8 fitted directly: eq8_phi_c_fixed (stderr 0), eq8_mu_c eq8_mu_F eq8_b_sqrt_K0 and
/// its diagnostics.
std::vector<NamedValue> mu_of_phi_rows(const MuOfPhiFit& fit);
/// Divergence: <f>_A <f>_n, <f>_phi_c (or <f>_phi_c_fixed, stderr 0) and diagnostics,
/// <f> = f_tau or f_p.
std::vector<NamedValue> divergence_rows(const DivergenceFit& fit);
/// Dissipation fraction: <name>_c, <name>_alpha (or <name>_alpha_fixed, stderr 0) and
/// diagnostics.
std::vector<NamedValue> dissipation_rows(const DissipationFractionFit& fit);

void write_named_values(const std::string& path, const std::vector<std::string>& comments,
                        const std::vector<NamedValue>& rows);
void write_correlation(const std::string& path, const std::vector<std::string>& comments,
                       const NllsResult& fit);
/// The same rows and the global fit's correlation matrix as HDF5: group /constants/<name> with
/// attributes `value` and `stderr` per row; dataset /correlation (n x n) with attribute `names`
/// (space-separated); root attribute `notes` (the comments, one a line).
void write_constants_h5(const std::string& path, const std::vector<std::string>& comments,
                        const std::vector<NamedValue>& rows, const NllsResult& fit);
void write_collapse(const std::string& path, const std::vector<std::string>& comments,
                    const CollapseReport& report);
void write_collapse_families(const std::string& path, const std::vector<std::string>& comments,
                             const CollapseReport& report);

}  // namespace densus::analysis
