#include "engine/observers/block_average.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace densus {
namespace {

/// Mean about the first sample: exact for a constant series, and no cancellation for a small
/// signal on a large offset (phi ~ 0.8 fluctuating by 1e-4).
double mean_of(std::span<const double> x) {
  const double shift = x.front();
  double sum = 0.0;
  for (const double v : x) sum += v - shift;
  return shift + sum / static_cast<double>(x.size());
}

}  // namespace

std::vector<BlockLevel> blocking_levels(std::span<const double> series) {
  std::vector<double> x(series.begin(), series.end());
  std::vector<BlockLevel> levels;
  for (std::size_t block_size = 1; x.size() >= 2; block_size *= 2) {
    const double n = static_cast<double>(x.size());
    const double mean = mean_of(x);
    double squares = 0.0;
    for (const double v : x) squares += (v - mean) * (v - mean);
    BlockLevel level;
    level.block_size = block_size;
    level.n_blocks = x.size();
    level.std_error = std::sqrt(squares / (n * (n - 1.0)));
    level.std_error_error = level.std_error / std::sqrt(2.0 * (n - 1.0));
    levels.push_back(level);

    for (std::size_t i = 0; i < x.size() / 2; ++i) x[i] = 0.5 * (x[2 * i] + x[2 * i + 1]);
    x.resize(x.size() / 2);
  }
  return levels;
}

BlockAverage block_average(std::span<const double> series, std::size_t min_blocks) {
  if (series.empty()) throw std::invalid_argument("block_average: empty series");
  BlockAverage result;
  result.mean = mean_of(series);
  const std::vector<BlockLevel> levels = blocking_levels(series);
  if (levels.empty()) {  // a single sample: no error estimate
    result.std_error = std::numeric_limits<double>::quiet_NaN();
    result.n_blocks = result.block_size = 1;
    return result;
  }

  // Lee et al.'s criterion; a constant series (SE_1 = 0) is converged at level 0.
  const double naive = levels.front().std_error;
  const double n = static_cast<double>(series.size());
  std::optional<std::size_t> optimal;
  for (std::size_t j = 0; j < levels.size() && !optimal; ++j) {
    const double b = static_cast<double>(levels[j].block_size);
    const double ratio = naive > 0.0 ? levels[j].std_error / naive : 1.0;
    if (naive == 0.0 || b * b * b > 2.0 * n * std::pow(ratio, 4)) optimal = j;
  }

  std::size_t chosen = 0;
  result.converged = optimal && levels[*optimal].n_blocks >= min_blocks;
  if (result.converged) {
    chosen = *optimal;
  } else {  // best available: the coarsest level that still has min_blocks blocks
    while (chosen + 1 < levels.size() && levels[chosen + 1].n_blocks >= min_blocks) ++chosen;
  }
  const BlockLevel& level = levels[chosen];
  result.std_error = level.std_error;
  result.n_blocks = level.n_blocks;
  result.block_size = level.block_size;
  result.tau_int = naive > 0.0 ? 0.5 * std::pow(level.std_error / naive, 2) : 0.5;
  return result;
}

std::optional<std::size_t> steady_state_start(std::span<const double> series, double k_sigma,
                                              std::size_t windows) {
  const std::size_t half = series.size() / 2;
  if (windows == 0 || half / windows < 2) return std::nullopt;
  const std::span<const double> reference = series.subspan(half);
  const BlockAverage ref = block_average(reference);
  const double e = ref.std_error;

  // A reference that still drifts would make every comparison meaningless.
  const std::size_t quarter = reference.size() / 2;
  const double drift = mean_of(reference.first(quarter)) - mean_of(reference.subspan(quarter));
  if (std::abs(drift) > k_sigma * 2.0 * e) return std::nullopt;

  const std::size_t w = half / windows;
  const double window_error =
      e * std::sqrt(1.0 + static_cast<double>(reference.size()) / static_cast<double>(w));
  for (std::size_t j = windows; j-- > 0;) {
    if (std::abs(mean_of(series.subspan(j * w, w)) - ref.mean) > k_sigma * window_error) {
      if (j + 1 == windows) return std::nullopt;  // not settled by mid-run
      return (j + 1) * w;
    }
  }
  return 0;
}

}  // namespace densus
