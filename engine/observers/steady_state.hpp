#pragma once
// The summary of a run and its stop rule, from the sampled series.
//
// Transient: steady_state_start (block_average.hpp) on each of the stop observables (mu and
// phi); the later of the two starts is cut from every series. Error bars: Flyvbjerg–Petersen
// blocking with Lee's plateau rule on what remains. Stop rule: both standard errors at or
// below their targets with converged blocking, and the band in momentum balance: its P^p
// within max_pressure_imbalance of the wall's load. A packing still dilating or compacting
// (the viscous Darcy transient) can have small, converged errors about a drifting mean; the
// balance tells it from a steady flow. A target of 0 never stops the run early.
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "engine/observers/block_average.hpp"

namespace densus {

struct Summary {
  std::size_t first_sample = 0;  ///< samples before this are the transient
  bool steady = false;           ///< a steady state was found
  std::map<std::string, BlockAverage> values;
};

/// Summarises every series after the common steady start of `stop_names`.
Summary summarise(const std::map<std::string, std::vector<double>>& series,
                  const std::vector<std::string>& stop_names);

/// A function of means, f(<x_1>, ..., <x_n>), with its blocking error from the linearised
/// series z_k = sum_a df/dm_a x_a,k (exact to first order, correlations between the x_a
/// included). Ratios such as mu = <tau>/<P> are estimated this way, not as means of ratios.
BlockAverage derived_average(const std::vector<std::span<const double>>& series,
                             const std::function<double(const std::vector<double>&)>& f);

/// True when every stop observable has a converged error at or below its target (> 0) and,
/// if the summary has the band's "pressure" and the wall's "cell.normal_stress_top",
/// |P_band / P_wall - 1| <= max_pressure_imbalance.
bool targets_reached(const Summary& s, const std::map<std::string, double>& targets,
                     double max_pressure_imbalance = 0.1);

}  // namespace densus
