#pragma once
// The engine's cost per particle-step, by kind of run, behind the runner's estimates (--dry-run,
// the cheapest-first order, the campaign's ETA). The finished runs of the campaigns' result
// directories measure it on the machine at hand (each result's /run particle_steps_per_second,
// the speed of its sheared part): the median of each kind, once there are enough runs of it.
// Otherwise the figures measured on the README's machine (2026-12-15), which a faster machine
// beats by ~2x (2026-12-24: dry 7-11 ns, wet 15-20).
// And the stop rule's share of the strain cap: a run with error targets stops when it reaches
// them, measured (paper tier, 2026-12-24) at ~0.9 of its cap at I >= 0.05 and ~0.25 at
// I = 10^-3.5, so an estimate at the cap reads several times too long at low I. The finished
// runs with targets give each run's expected share, from those at about its I.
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

  /// A finished run with error targets: log10 I, whether it is on the viscous side
  /// (I/J <= 1), and the share of its cap it took (the dilation's steps counted on both sides,
  /// as estimated_particle_steps() does).
  struct Stopped {
    double log_I;
    bool viscous;
    double share;
  };
  std::vector<Stopped> stopped;
  int min_runs = 3;  ///< finished runs a median needs
  /// Share of its cap a run is expected to take: 1 without error targets; else the median
  /// share of the finished runs with targets within 0.3 decade of its I on its side of I/J = 1
  /// (viscous points stop later: at I = 10^-3 they took 0.6-1 of their caps where the inertial
  /// ones took 0.3), or of all of those near its I when its side has fewer than min_runs;
  /// else 1.
  double cap_share(const RunParams& p) const;

  /// "20 ns per particle-step dry (default), 16.2 wet (median of 12 runs here), ...; runs with
  /// error targets at the measured share of their caps (31 runs here)"
  std::string describe() const;
};

/// The costs measured by the complete results (<id>.h5) in `dirs` (missing ones are skipped):
/// each kind with at least min_runs of them gets their median, the others keep the default;
/// and the shares of their caps that those with error targets took. Unreadable files are
/// skipped: a result's speed only informs an estimate.
StepCosts measured_step_costs(const std::vector<std::string>& dirs, int min_runs = 3);

}  // namespace densus::campaign
