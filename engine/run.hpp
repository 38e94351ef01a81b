#pragma once
// One campaign point from start to result file: build the cell, compress it under P, shear
// it at the imposed I, sample, and write the HDF5 result. The engine's one entry point.
#include <functional>
#include <stdexcept>
#include <string>

#include "engine/io/parameters.hpp"
#include "engine/observers/time_series.hpp"

namespace densus {

struct RunReport {
  TimeSeries series;
  double wall_seconds = 0.0;
  double particle_steps_per_second = 0.0;
  std::int64_t steps = 0;
  double dt = 0.0, lx = 0.0;
};

/// Runs the point; `progress(strain_done, strain_total)` is called after every sample.
RunReport run_point(const RunParams& p, const std::string& campaign_text = "",
                    const std::function<void(double, double)>& progress = {});

/// Thrown when the run stops being physical; the message names step, particle and cause.
struct UnstableRun : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace densus
