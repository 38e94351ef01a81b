#pragma once
// Statistics of a correlated time series sampled in steady state: the mean, its standard error
// by blocking, and where the start-up transient ends.
//
// Blocking (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)): average neighbouring pairs
// again and again; once blocks are longer than the correlation time, the block means are
// independent and the naive standard error of the mean stops growing (the plateau). The level is
// chosen by the criterion of Lee et al. (Phys. Rev. E 83, 066706 (2011), Eq. 14; also pyblock)
// or, for series too short for it, by extrapolating the blocking curve; see block_average().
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

/// How block_average() obtained its standard error.
enum class BlockMethod {
  plateau = 0,       ///< Lee's level, with >= min_blocks blocks
  extrapolated = 1,  ///< fit of the blocking curve, extrapolated to infinite block size
  coarsest = 2,      ///< too few levels to fit: the coarsest level with >= min_blocks blocks
};

/// The steady-state average of a series.
struct BlockAverage {
  double mean = 0.0;
  double std_error = 0.0;      ///< standard error of the mean (see block_average())
  std::size_t n_blocks = 0;    ///< blocks at the chosen level (see block_average())
  std::size_t block_size = 0;  ///< samples per block at the chosen level
  double tau_int = 0.5;        ///< integrated autocorrelation time in samples (see below)
  bool converged = false;      ///< the error is trustworthy (see block_average())
  BlockMethod method = BlockMethod::coarsest;
  double fit_time = 0.0;       ///< extrapolated: correlation time t of the fit, in samples
  std::size_t fit_levels = 0;  ///< extrapolated: levels in the fit
  double fit_relative_error = 0.0;  ///< extrapolated: formal relative uncertainty of SE^2
};

/// All blocking levels of `series`, from the raw samples (level 0) down to 2 blocks. A level with
/// an odd count drops its last sample before halving.
std::vector<BlockLevel> blocking_levels(std::span<const double> series);

/// Mean and standard error of `series` by blocking.
///
/// 1. Level rule (Lee et al. 2011, Eq. 14): the smallest block size B with
///      B^3 > 2 N (SE_B / SE_1)^4,
///    SE_B being the naive error with blocks of B samples. (SE_B / SE_1)^2 estimates 2 tau_int,
///    so this is B^3 > 2 N (2 tau_int)^2: blocks long enough that their residual correlation
///    (a bias ~ tau_int / B) is about as small as the statistical noise of the error
///    (~ sqrt(B / N)). If that level has >= min_blocks blocks: method = plateau, converged,
///    and nothing below applies (this is the rule of earlier versions, unchanged).
///    On AR(1) series (N / tau_int from 650 to 1e5) it was unbiased within 1-4 %, where
///    Jonsson's chi^2 test (Phys. Rev. E 98, 043304 (2018)) read 3-13 % low, at the price of
///    fewer blocks (a noisier error estimate). It needs N >~ 180 tau_int.
/// 2. Otherwise (method = extrapolated) the blocking curve is extrapolated to infinite blocks:
///    the levels with 4..64 blocks are fitted by the curve of an exponentially correlated
///    process, whose expectation is exact at every block size, including the finite-count
///    bias of few blocks (N_j = n B samples used by a level of n blocks of B):
///      E[SE_B^2] = V_inf (N / N_j) (n f(B) - f(N_j)) / (n - 1),  f(M) = 1 - t (1 - e^(-M/t)) / M,
///    by maximum likelihood (SE_B^2 ~ E[SE_B^2] chi^2_(n-1) / (n - 1), levels taken as
///    independent; V_inf in closed form, the time t on a log grid from 1/4 sample to N / 4).
///    std_error^2 = V_inf f(N), but never below the error of the coarsest level with
///    >= min_blocks blocks, which stays the reported level (n_blocks, block_size).
///    converged = N >= 50 max(tau_int, t) and the fit's formal relative uncertainty of
///    std_error^2 (Fisher information, fit_relative_error) <= 1.
///    Fewer than 3 such levels (N < 16): method = coarsest, not converged, and the estimate
///    is that level's (level 0 if none), only a lower bound on the true error.
///
/// tau_int = 0.5 (std_error / SE_1)^2 in samples (Sokal's convention: 0.5 for white noise,
/// N / (2 tau_int) independent samples, (1 + a) / (2 (1 - a)) for AR(1) with coefficient a).
/// Throws std::invalid_argument on an empty series; one sample gives a NaN error.
///
/// Measured (tests/unit/test_block_average.cpp, which prints this table; AR(1), 100-600
/// series per cell; ratio = mean SE_est / exact SE; cover = fraction with |mean| <= 2 SE_est,
/// ideally ~95 %; conv = fraction converged; old = Lee's level, else the coarsest 16-block
/// level, i.e. earlier versions):
///     N/tau_int               20    30    50   100   200  1000
///     a=0.98   old ratio    0.50  0.64  0.78  0.89  0.95  0.99
///                  cover    0.66  0.81  0.88  0.91  0.92  0.97
///                  conv     0     0     0     0.02  0.40  1
///              new ratio    1.03  1.03  1.01  1.04  1.03  0.99
///                  cover    0.87  0.91  0.91  0.93  0.93  0.97
///                  conv     0.07  0.20  0.57  0.83  0.93  1
///     a=0.995  old ratio          0.65  0.78  0.90  0.96
///                  cover          0.77  0.88  0.89  0.92
///              new ratio          1.04  1.00  1.03  1.03
///                  cover          0.89  0.93  0.91  0.95
///                  conv           0.21  0.55  0.84  0.92
/// An extrapolated error is noisy (its spread is 0.3-0.4 of itself at 30-100 tau_int), hence
/// a coverage somewhat below 95 %. Any flag computed from the same data passes, near its
/// limit, mostly the series whose error happens to read low: extrapolated and converged series
/// read 0.46-0.64 (cover 0.7-0.8) at 20-30 tau_int, 0.78 (0.88) at 50, 0.96 (0.92) at 100 and
/// 1.12 (0.97) at 200, the last because Lee's rule, applied first, takes the series whose
/// error reads low: at 200 tau_int its converged series read 0.81 (cover 0.89).
///
/// Choices, measured on the same ensembles: a linear fit SE_B^2 = A - C / B (the asymptotic
/// form) on levels with B >= 2 tau read ~0.88 (~0.88 cover) at 50 tau_int: few levels are
/// that far out, and nearer ones bend away from the line. Finer levels than 64 blocks are precise
/// but let fast modes steer the fit: on the mixture below they pulled the error to 0.5-0.8
/// and passed 80-99 % of the series as converged. A free white (already plateaued) component
/// added to the exponential improved the log-likelihood by > 0.5 in almost no series, and
/// used whenever better it gave a heavy upper tail (mean ratio up to 1.25). A tighter bound on
/// fit_relative_error (e.g. 0.5) rejects mostly series whose error reads high, making
/// converged series more biased.
///
/// Limitation, shown by a fast AR(1) (tau 4.5, 75 % of the variance) plus a slow one (tau 200,
/// 25 % of the variance but 94 % of the squared error; tau_int = 53): it is the slow mode that
/// must be sampled, N >~ 50 tau_slow (here ~190 tau_int). Old / new ratio 0.55/0.89,
/// 0.68/0.94, 0.82/0.92 and cover 0.70/0.85, 0.82/0.88, 0.89/0.91 at 50, 100, 200 tau_int; at
/// 200 the extrapolated converged series read 1.05 (cover 0.98). With N < ~10 tau_slow the
/// slow mode can hide in the noise of the coarse levels and the series then looks converged
/// with a short tau: at 20-30 tau_int (5-8 tau_slow), of 400 series Lee's rule flagged 1-15 %
/// converged with errors reading 0.26-0.29, the extrapolation another 24-38 % reading ~0.43.
BlockAverage block_average(std::span<const double> series, std::size_t min_blocks = 16);

/// Index of the first steady-state sample of `series`, or nullopt if no steady state is found.
///
/// Test: the last half is the reference (mean m, blocking error e: Lee's level or the coarsest
/// 16-block one, never extrapolated, as a drift would pass for a long correlation time and
/// inflate e). It must itself be steady: its two quarters may not differ by more than
/// k_sigma * 2 e. The first half is cut into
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
