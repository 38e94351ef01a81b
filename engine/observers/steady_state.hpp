#pragma once
// The summary of a run and its stop rule, from the sampled series.
//
// Transient: steady_state_start (block_average.hpp) on each of the stop observables (mu and
// phi); the later of the two starts is cut from every series. Error bars: Flyvbjerg–Petersen
// blocking with Lee's plateau rule on what remains. Stop rule: both standard errors at or
// below their targets with converged blocking. A target of 0 never stops the run early.
#include <map>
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

/// True when every stop observable has a converged error at or below its target (> 0).
bool targets_reached(const Summary& s, const std::map<std::string, double>& targets);

}  // namespace densus
