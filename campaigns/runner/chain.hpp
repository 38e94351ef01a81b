#pragma once
// A campaign point as a sequence of engine runs: one run for a fixed point; for a phi_target
// point, one run per search iterate, each continuing from the previous run's final state
// (start_from). A run whose result is already there and matches is skipped, so a search
// interrupted or killed at any point resumes where it was. A point with continuation =
// "higher_I" waits for its predecessor (link_continuations) and starts from its final state.
#include <deque>
#include <optional>
#include <string>

#include "campaigns/runner/phi_search.hpp"
#include "campaigns/runner/point.hpp"

namespace densus::campaign {

/// One engine invocation. status: pending, running, done, skipped, failed, interrupted,
/// submitted (to Slurm).
struct Run {
  std::string id;
  RunParams params;   ///< output = <dir>/<id>.h5
  std::string log;    ///< <dir>/<id>.log
  int iteration = 0;  ///< 0 for a fixed point; 1, 2, ... in a search
  std::string status = "pending";
  std::string note;         ///< why skipped / failed / rerun
  std::string git_version;  ///< of the result, once there
  std::optional<double> phi;
  double cost = 0.0;  ///< estimated core-seconds (point.hpp, estimated_seconds)
  std::string campaign;  ///< the campaign file, whose text the result file records
};

class Chain {
 public:
  /// Runs of `point` written to `dir`; their estimated costs at `costs` (step_costs.hpp).
  Chain(Point point, std::string campaign, std::string dir, StepCosts costs = {});

  /// The next run to start, after skipping every run whose result is already there; nullptr
  /// if the chain is running one or is over. The pointer stays valid.
  Run* next();
  /// Reports how the run returned by next() ended (exit status of densus_run, 128+signal).
  void finished(Run& run, int exit_status);

  bool over() const { return over_; }
  /// Not over, but its predecessor is not over yet either.
  bool waiting() const { return !over_ && predecessor_ && !predecessor_->over(); }
  const Chain* predecessor() const { return predecessor_; }
  /// The continuation that starts from this point's final state, if any.
  Chain* successor() const { return successor_; }
  bool failed() const { return failed_; }
  const Point& point() const { return point_; }
  const std::string& campaign() const { return campaign_; }
  const std::string& dir() const { return dir_; }
  const StepCosts& costs() const { return costs_; }
  const std::deque<Run>& runs() const { return runs_; }
  std::string outcome() const;  ///< one line: "done", "converged at I = ... after 3 runs", ...

 private:
  Run make_run(double inertial_number);
  /// Reads a finished or skipped run's phi and feeds it to the search; false if a search
  /// needs it and the result has none.
  bool record_phi(Run& run);

  Point point_;
  std::string campaign_, dir_;
  StepCosts costs_;
  std::deque<Run> runs_;
  std::optional<PhiSearch> search_;
  const Chain* predecessor_ = nullptr;  ///< continuation: the point whose final state we start from
  Chain* successor_ = nullptr;          ///< and the one that starts from ours
  friend void link_continuations(std::vector<Chain>& chains);
  bool busy_ = false, over_ = false, failed_ = false;
};

/// Links every point with continuation = "higher_I" to the point of the same file, [[grids]]
/// entry, seed and settings (inertial_number aside) at the next higher I. The first point of
/// such a sequence starts fresh. `chains` must not be resized afterwards.
void link_continuations(std::vector<Chain>& chains);

}  // namespace densus::campaign
