#pragma once
// The measured steady states the fits read: one row per campaign point, each with the control
// numbers and the measured volume fraction and friction coefficient with standard errors.
// Read from the engine's points table (columns `I_over_J I J phi phi_err mu mu_err`; other
// columns, e.g. a K formed with some input alpha, are ignored: the fits recompute
// K = J + alpha I^2 from I and J with their own alpha).
#include <cstddef>
#include <string>
#include <vector>

namespace densus::analysis {

/// Measured flow points, structure of arrays; all vectors have the same length.
struct FlowPoints {
  std::vector<double> I_over_J;      ///< rescaled confining pressure sqrt(rho P) d / eta_f
  std::vector<double> I;             ///< inertial number
  std::vector<double> J;             ///< viscous number
  std::vector<double> phi, phi_err;  ///< volume fraction and its standard error
  std::vector<double> mu, mu_err;    ///< friction coefficient tau/P and its standard error
  /// Optional (empty when the table lacks them): the band's pressure P^p and the wall's load,
  /// and each row's line in the file, for unbalanced_points().
  std::vector<double> pressure, wall_pressure;
  /// Optional: the imposed inertial number (densus_export --param=inertial_number) and the
  /// number of grains, which tell the replicates of one campaign point apart from other points
  /// (merge_replicates()).
  std::vector<double> imposed_I, n_grains;
  /// Optional: densus_export's replicate_of, a hash of every run parameter but the seed; when
  /// present, rows are replicates exactly when it is equal (merge_replicates()).
  std::vector<std::string> replicate_of;
  std::vector<std::size_t> line;
  std::vector<std::string> merged_lines;  ///< after merge_replicates(): "8,11,35" for each row
  std::string source;  ///< the file the rows came from

  std::size_t size() const { return I.size(); }
};

/// Points out of pressure balance. In a steady state momentum balance makes the band's P^p equal
/// to the wall's load; a point whose |P_band / P_wall - 1| exceeds max_imbalance is still
/// relaxing (e.g. the viscous regime's Darcy transient: the drag of a dilating or compacting
/// packing carries part of the load), so its (phi, mu, J) are not those of a steady flow.
/// Returns one "file:line: ..." message per such row, and removes the rows unless keep. No-op
/// when the table has no pressure columns. Run it after merge_replicates(): at 200 grains the
/// band's pressure of one 6-strain run is off by up to 25 % by fluctuation alone, while a
/// transient shows in every seed.
std::vector<std::string> unbalanced_points(FlowPoints& points, double max_imbalance, bool keep);
inline constexpr double kPressureImbalance = 0.1;  ///< default max_imbalance
/// |P_band / P_wall - 1| <= max_imbalance (false for NaN): the test of unbalanced_points().
bool pressure_balanced(double pressure, double wall_pressure, double max_imbalance);
/// Equal values of a run parameter read back from a table (I/J, imposed I, n_grains, e):
/// within a relative 1e-9, as the tables print them.
bool same_control_number(double a, double b);

/// The fitted range of Eqs. 6-7. They generalise laws found at small I and J (the paper's
/// refs. daCruz05, BGP11); at large J the viscous branch bends away from b sqrt(J) (Boyer's
/// phi_c/(1 + sqrt J)) sooner than the inertial one does from b sqrt(alpha) I, so a fit over a
/// wide K range mixes the two curvatures (campaigns/VISCOUS_BRANCH.md). beyond_K marks the rows
/// with K = J + alpha I^2 > max_K (or NaN); points_beyond_K removes them, with one
/// "file:line: ..." message each.
std::vector<bool> beyond_K(const FlowPoints& points, double alpha, double max_K);
std::vector<std::string> points_beyond_K(FlowPoints& points, double alpha, double max_K);
/// Removes the rows r with drop[r] from every column (drop has one entry per row).
void drop_rows(FlowPoints& points, const std::vector<bool>& drop);

/// Replicates: rows of one campaign point run with different seeds, i.e. an equal replicate_of
/// key or, in a table without one, equal I/J, imposed I and (when the table has it) n_grains,
/// within a relative 1e-9 (such a table must not mix points that differ in another parameter
/// only, e.g. the restitution). Each group becomes one row, the plain mean of its
/// replicates (every seed an equally valid realisation), with the standard error
///     max(block, scatter),  block = sqrt(sum err_r^2) / n,  scatter = s / sqrt(n),
/// s the replicates' sample standard deviation. A short run's block error misses fluctuations
/// slower than its longest blocks; the spread between seeds does not. Applies to phi and mu; I,
/// J and the pressures are averaged. Returns one "file:lines: ..." message per merged group.
/// No-op when the table has neither a replicate_of nor an imposed_I column.
std::vector<std::string> merge_replicates(FlowPoints& points);

/// Reads and checks the points table; errors name the file, line and column.
FlowPoints read_flow_points(const std::string& path);

/// Throws std::invalid_argument unless all columns have equal length, every value is finite,
/// I, J, I/J are positive and the standard errors are positive. `source` names the data.
void check_flow_points(const FlowPoints& points, const std::string& source);

/// One I/J family: the rows sharing a value of I/J.
struct Family {
  double I_over_J = 0.0;          ///< the smallest I/J of its rows (they agree within tolerance)
  std::vector<std::size_t> rows;  ///< row indices into FlowPoints, in input order
};

/// Groups rows into families of equal I/J within a relative tolerance, sorted by I/J.
std::vector<Family> group_families(const std::vector<double>& I_over_J,
                                   double relative_tolerance = 1e-3);

}  // namespace densus::analysis
