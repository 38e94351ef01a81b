#pragma once
// The engine's cost per particle-step, by kind of run, behind the runner's estimates (--dry-run,
// the cheapest-first order, the campaign's ETA). The finished runs of the campaigns' result
// directories measure it on the machine at hand (each result's /run particle_steps_per_second,
// the speed of its sheared part): the median of each kind, once there are enough runs of it.
// Otherwise the figures measured on the README's machine (2026-12-15), which a faster machine
// beats by ~2x (2026-12-24: dry 7-11 ns, wet 15-20).
#include <string>
#include <vector>

#include "engine/io/parameters.hpp"

namespace densus::campaign {

struct StepCosts {
  enum Kind { dry, wet, lubricated };  ///< wet: drag and the fluid profile; lubricated: films too
  /// ns per particle-step at N ~ 1000: dry 20, wet 50, lubricated 170 (the median of the paper
  /// tier's first 7 Fig. 1 runs, 149-230 by their own clocks beside another job).
  double ns[3] = {20.0, 50.0, 170.0};
  int runs[3] = {0, 0, 0};  ///< finished runs behind ns[k]; 0: the default
  static Kind kind_of(const RunParams& p);
  double of(const RunParams& p) const { return ns[kind_of(p)]; }
  /// "20 ns per particle-step dry (default), 16.2 wet (median of 12 runs here), ..."
  std::string describe() const;
};

/// The costs measured by the complete results (<id>.h5) in `dirs` (missing ones are skipped):
/// each kind with at least min_runs of them gets their median, the others keep the default.
/// Unreadable files are skipped: a result's speed only informs an estimate.
StepCosts measured_step_costs(const std::vector<std::string>& dirs, int min_runs = 3);

}  // namespace densus::campaign
