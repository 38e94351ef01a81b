#pragma once
// Running a campaign through Slurm: one job-array task per run that is ready now, each task
// running densus_run with that run's arguments and writing the same <id>.h5 and <id>.log as a
// local run. The script goes to <results>/slurm/<stamp>.sbatch (task output beside it) and is
// submitted with `sbatch --parsable`. A phi_target search advances by one iterate per
// submission: run the campaign again (with --slurm) once the array is done.
#include <string>
#include <vector>

#include "campaigns/runner/chain.hpp"

namespace densus::campaign {

struct SlurmJob {
  std::string script;  ///< path of the sbatch script
  std::string job_id;  ///< from sbatch --parsable
};

/// Writes the array script for `runs` (absolute paths throughout).
std::string write_sbatch_script(const std::vector<const Run*>& runs, const std::string& engine,
                                const std::string& slurm_dir);
/// Writes and submits; throws std::runtime_error with sbatch's output if it fails.
SlurmJob submit_slurm(const std::vector<const Run*>& runs, const std::string& engine,
                      const std::string& slurm_dir, const std::vector<std::string>& sbatch_args);

}  // namespace densus::campaign
