#pragma once
// One campaign point from start to result file (issue 4's protocol):
//   1. start: resume from <output>.ckpt.h5 if it exists and holds the same parameters; else
//      from another point's final state (`start_from`, continuation: grains reset to the new
//      affine profile); else build a cell and compress it under P;
//   2. shear, sampling the observables every `sample_strain`, checkpointing every
//      `checkpoint_seconds` of wall-clock (at sample boundaries, so a resumed run continues
//      bit for bit);
//   3. every `check_strain`, the stop rule (engine/observers/steady_state.hpp): the
//      transient is cut, and the run stops once stderr(mu) and stderr(phi) reach their
//      targets; `strain` is a cap, and a point that hits it says so (status "strain_cap");
//   4. the result file (summary, time series, provenance) and the final state
//      <output stem>.state.h5 are written atomically; the checkpoint is removed.
#include <functional>
#include <stdexcept>
#include <string>

#include "engine/guard.hpp"
#include "engine/io/parameters.hpp"
#include "engine/observers/time_series.hpp"

namespace densus {

struct RunReport {
  TimeSeries series;
  std::string status;  ///< "converged", "strain_cap" or "interrupted"
  double wall_seconds = 0.0;
  double particle_steps_per_second = 0.0;
  std::int64_t steps = 0;
  double dt = 0.0, lx = 0.0;
  std::string started_from;  ///< "fresh", "checkpoint" or the start_from path
};

struct RunHooks {
  /// Called after every sample with (strain done, strain cap).
  std::function<void(double, double)> progress;
  /// Called every 1000 steps of the free-dilation preparation (relax_dilation) with (strain
  /// done in it, dilation_strain).
  std::function<void(double, double)> dilation_progress;
  /// Polled at every sample and every 1000 steps of the free-dilation preparation: true stops
  /// the run after a checkpoint (status "interrupted"; rerunning resumes it, in either phase).
  /// The compression before the dilation is not checkpointed (seconds).
  std::function<bool()> should_stop;
};

RunReport run_point(const RunParams& p, const std::string& campaign_text = "",
                    const RunHooks& hooks = {});

/// Paths derived from the output path.
std::string checkpoint_path(const RunParams& p);
std::string state_path(const RunParams& p);
/// Where densus_run keeps its progress while it runs, for the campaign runner: one line
/// "<phase> <strain done> <strain of the phase>", phase "dilation" or "shear", replaced whole
/// (written beside, then renamed) at most once a second; removed when densus_run ends.
std::string progress_path(const RunParams& p);

}  // namespace densus
