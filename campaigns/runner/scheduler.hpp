#pragma once
// Runs the chains' engine runs as child processes, `jobs` at a time (one core each: the
// engine's `threads` defaults to 1; OMP_NUM_THREADS=1 unless set, for any library's threads).
// Each child is `densus_run key=value ...`, with stdout and stderr appended to the run's own
// log, in its own process group (so a terminal's Ctrl-C reaches only the runner), and with
// SIGTERM as its parent-death signal (a runner killed by -9 still stops its children, which
// checkpoint and exit).
//
// SIGINT/SIGTERM: no new run starts; every child gets SIGTERM, checkpoints at its next sample
// and exits 130; after 120 s (or a second signal) the rest get SIGKILL. A failed run is
// reported and the others go on.
#include <functional>
#include <string>
#include <vector>

#include "campaigns/runner/chain.hpp"
#include "campaigns/runner/progress.hpp"

namespace densus::campaign {

/// Which ready run starts when a job frees. Cheapest first (by the estimated core-seconds)
/// by default: a tier too long for one sitting (the paper tier, ~1/I a point) is interrupted
/// with the most points finished, and resumes with the long ones. `file`: the files' order.
enum class RunOrder { cheapest, file };

struct SchedulerOptions {
  std::string engine;  ///< path of densus_run
  int jobs = 1;
  RunOrder order = RunOrder::cheapest;
};

/// Runs every chain to its end. `changed` is called after every state change (manifest).
/// Returns false if a signal stopped the campaign.
bool run_chains(std::vector<Chain>& chains, const SchedulerOptions& options, Progress& progress,
                const std::function<void()>& changed);

/// The argv of densus_run for a run: every engine key, explicitly.
std::vector<std::string> engine_arguments(const std::string& engine, const RunParams& p,
                                          const std::string& campaign = "");

}  // namespace densus::campaign
