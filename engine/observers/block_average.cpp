#include "engine/observers/block_average.hpp"

#include <algorithm>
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

namespace {

// Extrapolation of the blocking curve; the constants are discussed in the header.
constexpr std::size_t kFitMinBlocks = 4;     // coarser levels are mostly noise
constexpr std::size_t kFitMaxBlocks = 64;    // finer ones would let fast modes steer the fit
constexpr std::size_t kFitMinLevels = 3;
constexpr int kTimeGrid = 160;               // log-spaced times t from 1/4 sample to N / 4
constexpr double kConvergedLengths = 50.0;   // converged: N >= 50 max(tau_int, t) ...
constexpr double kMaxRelativeVariance = 1.0;  // ... and SE^2 formally known to within 100 %

/// Variance of the mean of M consecutive samples of a process with exponential correlation
/// time t, as a fraction of its value without the finite-M correction: 1 - t (1 - e^(-M/t)) / M.
double exp_fraction(double m, double t) {
  const double x = m / t;
  return x < 1e-8 ? 0.5 * x : 1.0 + std::expm1(-x) / x;
}

/// One level in the fit. With an exponential correlation of time t, a level of n blocks of B
/// samples (N_j = n B of the N samples used) has exactly
///   E[SE_B^2] = V_inf shape(t),   shape = (N / N_j) (n f(B) - f(N_j)) / (n - 1),
/// f = exp_fraction(., t), V_inf = the variance of the mean of N samples without the finite-N
/// correction (the true one is V_inf f(N)). SE_B^2 ~ E[SE_B^2] chi^2_nu / nu, nu = n - 1.
struct FitLevel {
  double y = 0.0;      // SE_B^2
  double nu = 0.0;     // n - 1
  double n = 0.0;      // blocks
  double b = 0.0;      // block size
  double scale = 0.0;  // N / N_j
  double shape(double t) const {
    return scale * (n * exp_fraction(b, t) - exp_fraction(n * b, t)) / (n - 1.0);
  }
};

/// Maximum-likelihood V_inf for a given t (closed form) and the profile log-likelihood.
struct ProfilePoint {
  double v_inf = 0.0;
  double log_likelihood = -std::numeric_limits<double>::infinity();
};

ProfilePoint profile(const std::vector<FitLevel>& levels, double t) {
  double sum_nu = 0.0, sum = 0.0;
  for (const FitLevel& l : levels) {
    sum_nu += l.nu;
    sum += l.nu * l.y / l.shape(t);
  }
  ProfilePoint p;
  p.v_inf = sum / sum_nu;
  if (!(p.v_inf > 0.0) || !std::isfinite(p.v_inf)) return p;
  p.log_likelihood = 0.0;
  for (const FitLevel& l : levels) {
    const double mu = p.v_inf * l.shape(t);
    p.log_likelihood -= 0.5 * l.nu * (std::log(mu) + l.y / mu);
  }
  return p;
}

struct Extrapolation {
  double variance = 0.0;        // of the mean of all N samples
  double time = 0.0;            // t of the fit
  double relative_error = 0.0;  // formal uncertainty of `variance`, relative
  std::size_t levels = 0;
};

/// Maximum-likelihood fit of the levels with kFitMinBlocks..kFitMaxBlocks blocks by the
/// exponential blocking curve; nullopt with fewer than kFitMinLevels of them, or none > 0.
std::optional<Extrapolation> extrapolate(const std::vector<BlockLevel>& all, double n_samples) {
  std::vector<FitLevel> levels;
  for (const BlockLevel& level : all) {
    if (level.n_blocks < kFitMinBlocks || level.n_blocks > kFitMaxBlocks) continue;
    FitLevel l;
    l.y = level.std_error * level.std_error;
    l.n = static_cast<double>(level.n_blocks);
    l.nu = l.n - 1.0;
    l.b = static_cast<double>(level.block_size);
    l.scale = n_samples / (l.n * l.b);
    levels.push_back(l);
  }
  if (levels.size() < kFitMinLevels) return std::nullopt;

  ProfilePoint best;
  double best_time = 0.0;
  const double t_min = 0.25, t_max = 0.25 * n_samples;
  for (int g = 0; g <= kTimeGrid; ++g) {
    const double t = t_min * std::pow(t_max / t_min, static_cast<double>(g) / kTimeGrid);
    const ProfilePoint p = profile(levels, t);
    if (p.log_likelihood > best.log_likelihood) {
      best = p;
      best_time = t;
    }
  }
  if (!std::isfinite(best.log_likelihood)) return std::nullopt;

  const double t = best_time, h = 1e-4;
  Extrapolation out;
  out.levels = levels.size();
  out.time = t;
  out.variance = best.v_inf * exp_fraction(n_samples, t);
  // Formal uncertainty (levels taken as independent) from the Fisher information in
  // (ln V_inf, ln t): I = sum nu / 2 (1, d_j)^T (1, d_j), d_j = d ln shape_j / d ln t.
  double i11 = 0.0, i12 = 0.0, i22 = 0.0;
  for (const FitLevel& l : levels) {
    const double d = (std::log(l.shape(t * (1.0 + h))) - std::log(l.shape(t * (1.0 - h)))) /
                     (2.0 * h);
    i11 += 0.5 * l.nu;
    i12 += 0.5 * l.nu * d;
    i22 += 0.5 * l.nu * d * d;
  }
  const double e = (std::log(exp_fraction(n_samples, t * (1.0 + h))) -
                    std::log(exp_fraction(n_samples, t * (1.0 - h)))) /
                   (2.0 * h);  // d ln f(N) / d ln t
  const double det = i11 * i22 - i12 * i12;
  const double var_log = det > 0.0 ? (i22 - 2.0 * e * i12 + e * e * i11) / det
                                   : std::numeric_limits<double>::infinity();
  out.relative_error = std::sqrt(std::max(var_log, 0.0));
  return out;
}

/// Lee's level, or the coarsest level with min_blocks blocks: the estimate of earlier versions
/// (the error is then a lower bound). `levels` receives the blocking levels.
BlockAverage plateau_average(std::span<const double> series, std::size_t min_blocks,
                             std::vector<BlockLevel>& levels) {
  if (series.empty()) throw std::invalid_argument("block_average: empty series");
  BlockAverage result;
  result.mean = mean_of(series);
  levels = blocking_levels(series);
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
    result.method = BlockMethod::plateau;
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

}  // namespace

BlockAverage block_average(std::span<const double> series, std::size_t min_blocks) {
  std::vector<BlockLevel> levels;
  BlockAverage result = plateau_average(series, min_blocks, levels);
  if (result.converged || levels.empty()) return result;
  const double n = static_cast<double>(series.size());
  const auto fit = extrapolate(levels, n);
  if (!fit || !(fit->variance > 0.0)) return result;

  const double naive = levels.front().std_error;
  result.method = BlockMethod::extrapolated;
  result.std_error = std::max(std::sqrt(fit->variance), result.std_error);
  result.tau_int = 0.5 * std::pow(result.std_error / naive, 2);  // naive > 0 here
  result.fit_time = fit->time;
  result.fit_levels = fit->levels;
  result.fit_relative_error = fit->relative_error;
  result.converged = n >= kConvergedLengths * std::max(result.tau_int, fit->time) &&
                     fit->relative_error <= kMaxRelativeVariance;
  return result;
}

std::optional<std::size_t> steady_state_start(std::span<const double> series, double k_sigma,
                                              std::size_t windows) {
  const std::size_t half = series.size() / 2;
  if (windows == 0 || half / windows < 2) return std::nullopt;
  const std::span<const double> reference = series.subspan(half);
  // The error of earlier versions (Lee's level or the coarsest 16-block one), not the
  // extrapolated one: a drifting reference has an ever-rising blocking curve, which the
  // extrapolation reads as a long correlation time, and the drift test would lose its power.
  std::vector<BlockLevel> levels;
  const BlockAverage ref = plateau_average(reference, 16, levels);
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
