// Blocking error and steady-state detection against series whose statistics are known exactly:
// AR(1) x_{n+1} = a x_n + g_n (g_n standard normal) has var = 1 / (1 - a^2) and, for large N,
// a standard error of the mean sqrt(var (1 + a) / (1 - a) / N).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "engine/observers/block_average.hpp"
#include "engine/rng.hpp"

namespace densus {
namespace {

/// Standard normal numbers by Box-Muller on the project's portable stream.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    const double r = std::sqrt(-2.0 * std::log(1.0 - rng_.uniform()));
    return r * std::cos(2.0 * M_PI * rng_.uniform());
  }

 private:
  Rng rng_;
};

/// A stationary AR(1) series (started from its stationary distribution).
std::vector<double> ar1(double a, std::size_t n, std::uint64_t seed) {
  Gaussian g(seed);
  std::vector<double> x(n);
  double v = g() / std::sqrt(1.0 - a * a);
  for (double& xi : x) {
    xi = v;
    v = a * v + g();
  }
  return x;
}

double exact_std_error(double a, std::size_t n) {
  return std::sqrt(1.0 / (1.0 - a * a) * (1.0 + a) / (1.0 - a) / static_cast<double>(n));
}

TEST(BlockAverage, LevelsOfASmallSeries) {
  const std::vector<double> x = {1, 2, 3, 4, 100, 0, 0, 0, 0, 7};  // 10 -> 5 -> 2 blocks
  const std::vector<BlockLevel> levels = blocking_levels(x);
  ASSERT_EQ(levels.size(), 3u);
  EXPECT_EQ(levels[1].block_size, 2u);
  EXPECT_EQ(levels[1].n_blocks, 5u);
  EXPECT_EQ(levels[2].n_blocks, 2u);  // the odd fifth block is dropped
  // Level 2 holds the means {2.5, 25}: s^2 = 253.125, SE = sqrt(s^2 / 2).
  EXPECT_NEAR(levels[2].std_error, std::sqrt(253.125 / 2.0), 1e-12);
  EXPECT_NEAR(levels[2].std_error_error, levels[2].std_error / std::sqrt(2.0), 1e-12);
}

TEST(BlockAverage, WhiteNoiseGivesSigmaOverSqrtN) {
  const std::size_t n = std::size_t{1} << 20;
  for (std::uint64_t seed : {1, 2, 3}) {
    const BlockAverage b = block_average(ar1(0.0, n, seed));
    EXPECT_TRUE(b.converged);
    EXPECT_NEAR(b.std_error / exact_std_error(0.0, n), 1.0, 0.05) << "seed " << seed;
    EXPECT_NEAR(b.tau_int, 0.5, 0.05);
    EXPECT_LT(std::abs(b.mean), 4.0 * b.std_error);
  }
}

TEST(BlockAverage, Ar1StandardErrorMatchesTheExactValue) {
  struct Case {
    double a;
    std::size_t n;
  };
  // N / tau_int ~ 1e5 and 2e4: long enough for a plateau with >= 100 blocks.
  for (const Case c : {Case{0.9, std::size_t{1} << 20}, Case{0.99, std::size_t{1} << 21}}) {
    for (std::uint64_t seed : {11, 12, 13}) {
      const BlockAverage b = block_average(ar1(c.a, c.n, seed));
      EXPECT_TRUE(b.converged);
      EXPECT_GE(b.n_blocks, 100u);
      EXPECT_NEAR(b.std_error / exact_std_error(c.a, c.n), 1.0, 0.15)
          << "a = " << c.a << ", seed " << seed;
      const double tau_exact = (1.0 + c.a) / (2.0 * (1.0 - c.a));  // 9.5 and 99.5
      EXPECT_NEAR(b.tau_int / tau_exact, 1.0, 0.3) << "a = " << c.a << ", seed " << seed;
    }
  }
}

TEST(BlockAverage, TooShortASeriesIsNotConvergedAndErrsLow) {
  const double a = 0.99;  // tau_int ~ 100 samples, series of 5 tau_int
  const std::size_t n = 512;
  for (std::uint64_t seed : {21, 22, 23}) {
    const BlockAverage b = block_average(ar1(a, n, seed));
    EXPECT_FALSE(b.converged) << "seed " << seed;
    EXPECT_EQ(b.n_blocks, 16u);  // the coarsest level with min_blocks blocks
    EXPECT_LT(b.std_error, exact_std_error(a, n));
  }
}

TEST(BlockAverage, DegenerateSeries) {
  const BlockAverage constant = block_average(std::vector<double>(1000, 0.8));
  EXPECT_EQ(constant.mean, 0.8);
  EXPECT_EQ(constant.std_error, 0.0);
  EXPECT_TRUE(constant.converged);
  EXPECT_EQ(constant.tau_int, 0.5);

  const BlockAverage one = block_average(std::vector<double>{3.0});
  EXPECT_EQ(one.mean, 3.0);
  EXPECT_TRUE(std::isnan(one.std_error));
  EXPECT_FALSE(one.converged);

  EXPECT_THROW(block_average(std::vector<double>{}), std::invalid_argument);
}

// --- steady-state detection ---------------------------------------------------------------

constexpr double noise_a = 0.9;
constexpr std::size_t run_length = std::size_t{1} << 17;
constexpr std::size_t window = run_length / 20;  // the default resolution, N / (2 * 10)

/// AR(1) noise plus the transient A sigma_x exp(-n / T); sigma_x is the noise's own spread.
std::vector<double> with_transient(double amplitude, double decay, std::uint64_t seed) {
  std::vector<double> x = ar1(noise_a, run_length, seed);
  const double sigma_x = 1.0 / std::sqrt(1.0 - noise_a * noise_a);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] += amplitude * sigma_x * std::exp(-static_cast<double>(i) / decay);
  }
  return x;
}

TEST(SteadyState, FindsTheEndOfAnExponentialTransient) {
  // Tolerance, in physical terms. Always: from `start` on, the transient shifts the kept mean by
  // less than 1.5 of its standard errors, and `start` lies after the transient has fallen below
  // the single-sample noise sigma_x. Normally: `start` is no later than one window after the
  // transient falls below that standard error (later only wastes data). A false alarm in the
  // steady part (~3 % of series, see StationarySeriesStartAtZero) may break the last one, so
  // it must hold for 4 of the 5 seeds.
  const double amplitude = 10.0;
  const double sigma_x = 1.0 / std::sqrt(1.0 - noise_a * noise_a);
  for (const double decay : {1000.0, 4000.0}) {
    int on_time = 0;
    for (std::uint64_t seed : {31, 32, 33, 34, 35}) {
      const auto start = steady_state_start(with_transient(amplitude, decay, seed));
      if (!start) continue;
      const double t = static_cast<double>(*start);
      const double kept = static_cast<double>(run_length) - t;
      const double bias = amplitude * sigma_x * decay * std::exp(-t / decay) / kept;
      const double std_error = exact_std_error(noise_a, run_length - *start);
      EXPECT_LT(bias, 1.5 * std_error) << "T = " << decay << ", seed " << seed;
      EXPECT_GE(t, decay * std::log(amplitude)) << "T = " << decay << ", seed " << seed;
      on_time += t <= decay * std::log(amplitude * sigma_x / std_error) + window;
    }
    EXPECT_GE(on_time, 4) << "T = " << decay;
  }
}

TEST(SteadyState, StationarySeriesStartAtZero) {
  // Measured over 2000 series: 0 in 96 %, nullopt in 0.5 %, otherwise a false alarm that
  // discards part of the first half. Allow 3 in 20 (fails by chance with probability ~1 %).
  int at_zero = 0;
  for (std::uint64_t seed = 100; seed < 120; ++seed) {
    const auto start = steady_state_start(ar1(noise_a, run_length, seed));
    at_zero += start == 0u;
    if (start) {
      EXPECT_LT(*start, run_length / 2);
    }
  }
  EXPECT_GE(at_zero, 17);
}

TEST(SteadyState, NoSteadyStateIsReportedAsNone) {
  // A transient still far above the noise at mid-run.
  EXPECT_FALSE(steady_state_start(with_transient(10.0, run_length, 41)).has_value());
  // A slow drift over the whole run, seen within the reference half.
  std::vector<double> drift = ar1(noise_a, run_length, 42);
  for (std::size_t i = 0; i < drift.size(); ++i) drift[i] += 1e-5 * static_cast<double>(i);
  EXPECT_FALSE(steady_state_start(drift).has_value());
  // Too short for 10 windows of 2 samples.
  EXPECT_FALSE(steady_state_start(std::vector<double>(39, 1.0)).has_value());
  EXPECT_EQ(steady_state_start(std::vector<double>(40, 1.0)), 0u);
}

}  // namespace
}  // namespace densus
