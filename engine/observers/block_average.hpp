#pragma once
// Statistics of a correlated time series sampled in steady state: the mean, its standard error
// by blocking, and where the start-up transient ends.
//
// Blocking (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)): average neighbouring pairs
// again and again; once blocks are longer than the correlation time, the block means are
// independent and the naive standard error of the mean stops growing (the plateau). The level is
// chosen by the criterion of Lee et al. (Phys. Rev. E 83, 066706 (2011), Eq. 14; also pyblock),
// see block_average().
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace densus {

/// One level of the blocking transformation.
struct BlockLevel {
  std::size_t block_size = 0;  ///< samples per block, 2^level
  std::size_t n_blocks = 0;
  double std_error = 0.0;        ///< naive standard error of the mean, sqrt(s^2 / n_blocks)
  double std_error_error = 0.0;  ///< its own uncertainty, std_error / sqrt(2 (n_blocks - 1))
};

/// The steady-state average of a series.
struct BlockAverage {
  double mean = 0.0;
  double std_error = 0.0;      ///< standard error of the mean, at the chosen level
  std::size_t n_blocks = 0;    ///< blocks at the chosen level
  std::size_t block_size = 0;  ///< samples per block at the chosen level
  double tau_int = 0.5;        ///< integrated autocorrelation time in samples (see below)
  bool converged = false;      ///< the chosen level exists and has >= min_blocks blocks
};

/// All blocking levels of `series`, from the raw samples (level 0) down to 2 blocks. A level with
/// an odd count drops its last sample before halving.
std::vector<BlockLevel> blocking_levels(std::span<const double> series);

/// Mean and standard error of `series` by blocking.
///
/// Level rule (Lee et al. 2011, Eq. 14): the smallest block size B with
///   B^3 > 2 N (SE_B / SE_1)^4,
/// SE_B being the naive error with blocks of B samples. (SE_B / SE_1)^2 estimates 2 tau_int, so
/// this is B^3 > 2 N (2 tau_int)^2: blocks long enough that their residual correlation (a bias
/// ~ tau_int / B) is about as small as the statistical noise of the error (~ sqrt(B / N)).
/// On AR(1) series (N / tau_int from 650 to 1e5) this rule was unbiased within 1-4 %, where
/// Jonsson's chi^2 test (Phys. Rev. E 98, 043304 (2018)) read 3-13 % low, at the price of fewer
/// blocks (a noisier error estimate).
/// converged = that level exists and has >= min_blocks blocks. Otherwise (series too short for
/// its correlation time) converged = false and the estimate is that of the coarsest level with
/// >= min_blocks blocks (level 0 if none): then only a lower bound on the true error.
///
/// tau_int = 0.5 (std_error / SE_1)^2 in samples (Sokal's convention: 0.5 for white noise,
/// N / (2 tau_int) independent samples, (1 + a) / (2 (1 - a)) for AR(1) with coefficient a).
/// Throws std::invalid_argument on an empty series; one sample gives a NaN error.
BlockAverage block_average(std::span<const double> series, std::size_t min_blocks = 16);

/// Index of the first steady-state sample of `series`, or nullopt if no steady state is found.
///
/// Test: the last half is the reference (mean m, blocking error e). It must itself be steady:
/// its two quarters may not differ by more than k_sigma * 2 e. The first half is cut into
/// `windows` equal windows of w samples. Under the null hypothesis a window has the reference's
/// statistics, so its mean differs from m with error e * sqrt(1 + (N/2) / w). Steady state
/// starts after the last window that fails |mean - m| <= k_sigma * error; 0 if none fails.
/// nullopt if the reference drifts, if the window ending at N/2 still fails (run longer), or
/// if the series is too short (fewer than 2 samples per window).
///
/// Resolution is one window, N / (2 windows). Measured on AR(1) noise with the defaults: a
/// stationary series gives 0 in ~96 % of cases and nullopt in ~0.5 % (a false alarm otherwise
/// discards part of the first half: data lost, no bias). After an exponential transient of
/// 10 sigma with decay time N/130 or N/33, the bias left in the mean of the kept samples stayed
/// below one standard error; a slower one (decay N/16) left up to ~2. Per-window tests are used
/// because a test on the mean of everything after a candidate start lets the steady part
/// dilute the transient, and misses it longer.
std::optional<std::size_t> steady_state_start(std::span<const double> series, double k_sigma = 3.0,
                                              std::size_t windows = 10);

}  // namespace densus
