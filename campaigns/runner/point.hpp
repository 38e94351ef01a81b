#pragma once
// From a point's settings to what the engine runs. The control numbers (PHYSICS-NOTES "Units"):
//   I/J = sqrt(rho P) d / eta_f (0 = dry), J = I / (I/J), K = J + alpha I^2.
// A point gives I/J and one of: I (inertial_number); K, solved for I with the campaign's
// alpha; or phi_target, for which the runner searches I (phi_search.hpp), starting from the
// point's I or K if it gives one, else from I = 0.01. Every engine value is checked by the
// engine's own parser and validate(), so the ranges live in one place.
#include <set>
#include <string>
#include <vector>

#include "campaigns/runner/phi_search.hpp"
#include "campaigns/runner/settings.hpp"
#include "campaigns/runner/step_costs.hpp"
#include "engine/io/parameters.hpp"

namespace densus::campaign {

enum class Control { inertial_number, K, phi_target };

struct Point {
  std::string file, label;
  int line = 0;
  Control control = Control::inertial_number;
  double K = 0.0;           ///< as given (Control::K), else 0
  double phi_target = 0.0;  ///< Control::phi_target only
  double phi_tolerance = 0.005;
  int phi_max_runs = 6;
  double phi_slope = PhiSearch::assumed_slope;  ///< dphi/d ln I of the first step
  int replicate = 0;                    ///< 0, 1, ...: seed = the point's seed + replicate
  /// continuation = "higher_I": starts from the final state of the point of the same
  /// [[grids]] entry, seed and settings at the next higher I (link_continuations).
  bool continues_from_higher_I = false;
  RunParams params;                     ///< inertial_number = the run's I (the start, for searches)
  std::set<std::string> explicit_keys;  ///< engine keys the campaign sets (they make the identity)
};

/// I from K at given I/J and alpha: the positive root of alpha I^2 + I/(I/J) = K, written
/// 2K / (1/r + sqrt(1/r^2 + 4 alpha K)) to stay accurate at either end; I/J = 0 (dry):
/// I = sqrt(K/alpha). Returns 0 when there is no solution (alpha = 0 and dry).
double inertial_from_K(double K, double I_over_J, double alpha);
/// K = I/(I/J) + alpha I^2 (the dry point has J = 0).
double K_of(double inertial_number, double I_over_J, double alpha);

/// Resolves every point of every campaign: control numbers, engine validation, replicates,
/// duplicates (within and across files). Throws InputError listing every problem.
std::vector<Point> resolve_points(const std::vector<Campaign>& campaigns);

/// The sequence of a continuation = "higher_I" point: its file, [[grids]] entry (header line)
/// and run identity but for I. Points of one sequence continue each from the next higher I.
std::string continuation_sequence(const Point& p);

/// Strain a run shears for at most: its free dilation (wet runs only, relax_dilation) and its
/// strain cap.
double sheared_strain(const RunParams& p);
/// Estimated cost of a run in particle-steps: n_grains x sheared_strain / (I dt) (walls and
/// the compression of the packing not counted).
double estimated_particle_steps(const RunParams& p);
/// Estimated core-seconds of a run: estimated_particle_steps x the share of its cap it is
/// expected to take x its kind's cost per particle-step (step_costs.hpp; by default the
/// whole cap and the README machine's costs).
double estimated_seconds(const RunParams& p, const StepCosts& costs = {});

}  // namespace densus::campaign
