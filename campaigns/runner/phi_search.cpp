#include "campaigns/runner/phi_search.hpp"

#include <algorithm>
#include <cmath>

namespace densus::campaign {

PhiSearch::PhiSearch(double target, double tolerance, int max_runs, double start, double slope)
    : target_(target), tolerance_(tolerance), max_runs_(max_runs), start_(start), slope_(slope) {}

bool PhiSearch::converged() const {
  return !iterates_.empty() && std::abs(iterates_.back().phi - target_) <= tolerance_;
}

void PhiSearch::record(double inertial_number, double phi) {
  iterates_.push_back({inertial_number, phi});
}

std::optional<double> PhiSearch::next() const {
  if (iterates_.empty()) return start_;
  if (converged() || static_cast<int>(iterates_.size()) >= max_runs_) return std::nullopt;
  const PhiIterate& b = iterates_.back();
  double slope = slope_;
  if (iterates_.size() >= 2) {
    const PhiIterate& a = iterates_[iterates_.size() - 2];
    const double dx = std::log(b.inertial_number) - std::log(a.inertial_number);
    if (dx != 0.0 && (b.phi - a.phi) / dx < 0.0) slope = (b.phi - a.phi) / dx;
  }
  const double step = std::clamp((target_ - b.phi) / slope, -max_step, max_step);
  const double I = std::clamp(b.inertial_number * std::exp(step), I_min, I_max);
  if (I == b.inertial_number) return std::nullopt;  // pinned at a bound: nothing left to try
  return I;
}

}  // namespace densus::campaign
