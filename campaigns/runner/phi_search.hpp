#pragma once
// Finding the I that gives a target phi at fixed I/J (Fig. 1 at phi ~ 0.78): a secant search on
// x = ln I over measured results, one run per iterate. phi falls as I grows (phi = phi_c -
// b sqrt(K), K = J + alpha I^2), so:
//   - first step: Newton with an assumed slope dphi/dlnI, by default -0.02 (phi_c - phi ~ 0.03
//     and d ln sqrt(K) / d ln I between 1/2 and 1; a campaign may give its own, phi_slope);
//   - then the secant through the last two iterates, falling back to the assumed slope when
//     noise makes the measured slope non-negative;
//   - each step is capped at a factor 10 in I, and I stays in [1e-4, 1].
// The search stops when |phi - target| <= tolerance (converged) or after max_runs runs.
// Pure logic: the runner feeds it measured phi; the unit tests feed it a model.
#include <optional>
#include <vector>

namespace densus::campaign {

struct PhiIterate {
  double inertial_number, phi;
};

class PhiSearch {
 public:
  /// slope: the assumed dphi/d ln I (< 0) of the first step and of the fallback.
  PhiSearch(double target, double tolerance, int max_runs, double start,
            double slope = assumed_slope);

  /// The I of the next run, or nullopt when the search is over.
  std::optional<double> next() const;
  /// Records a measured phi at I.
  void record(double inertial_number, double phi);

  bool converged() const;
  const std::vector<PhiIterate>& iterates() const { return iterates_; }

  static constexpr double assumed_slope = -0.02;         ///< dphi / d ln I
  static constexpr double max_step = 2.302585092994046;  ///< ln 10
  static constexpr double I_min = 1e-4, I_max = 1.0;     ///< around the paper's 10^-3.5 .. 10^-0.5

 private:
  double target_, tolerance_;
  int max_runs_;
  double start_, slope_;
  std::vector<PhiIterate> iterates_;
};

}  // namespace densus::campaign
