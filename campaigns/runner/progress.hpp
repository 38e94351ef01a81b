#pragma once
// Progress and ETA, for the campaign and for each running point. On a terminal: a block of
// lines redrawn in place (one for the campaign, one per running point), with events printed
// above it. Otherwise (a log): events as they happen and a status line every 30 s
// (densus_campaign --status-every).
//
// ETA: each run has an estimated cost (core-seconds, point.hpp); the campaign fraction is
// (cost of finished runs + cost x strain fraction of running ones) / cost of every run known,
// and ETA = elapsed x (1 - f) / f. A phi search adds runs as it goes, so its ETA grows then.
// A point's ETA is that of its phase: the time since the phase was first seen x (strain left /
// strain done since then), so that a point resumed half-way is not read as nearly done. Each
// point's phase and strain come from its progress file (engine/run.hpp, progress_path).
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace densus::campaign {

struct RunningPoint {
  std::string id, label;
  std::string phase;  ///< "dilation", "shear" or "" (compressing, resuming), from the run
  double strain_done = 0.0, strain_total = 0.0;  ///< of that phase (engine/run.hpp)
  double seconds = 0.0;                          ///< since it started
  double phase_eta = -1.0;  ///< seconds to the end of the phase; < 0 while unknown
};

struct CampaignStatus {
  int finished = 0, failed = 0, skipped = 0, waiting = 0;  ///< runs, this invocation
  double fraction = 0.0;                                   ///< of the known cost
  /// Of the known cost, the part done by this invocation (without what resumed runs had done
  /// before it): the campaign's ETA is elapsed x (1 - fraction) / fraction_here.
  double fraction_here = 0.0;
  std::vector<RunningPoint> running;
};

class Progress {
 public:
  /// status_every: seconds between two status lines when `out` is not a terminal.
  Progress(std::FILE* out, bool terminal, std::string title, double status_every = 30.0);
  /// A line that stays (start, done, failed, ...).
  void event(const std::string& line);
  /// The current state; redrawn on a terminal, printed every status_every seconds otherwise.
  void update(const CampaignStatus& status);
  /// Leaves the last state on screen.
  void finish();

  static std::string duration(double seconds);  ///< "1h02m", "3m05s", "12s"

 private:
  void clear();
  std::vector<std::string> lines(const CampaignStatus& s) const;

  std::FILE* out_;
  bool terminal_;
  std::string title_;
  double status_every_;
  std::chrono::steady_clock::time_point start_, last_print_;
  int drawn_ = 0;  ///< lines of the block now on screen
  CampaignStatus last_;
};

}  // namespace densus::campaign
