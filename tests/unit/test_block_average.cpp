// Blocking error and steady-state detection against series whose statistics are known exactly:
// AR(1) x_{n+1} = a x_n + g_n (g_n standard normal) has var = 1 / (1 - a^2) and, for large N,
// a standard error of the mean sqrt(var (1 + a) / (1 - a) / N).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/observers/block_average.hpp"
#include "engine/observers/steady_state.hpp"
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

TEST(BlockAverage, TooShortASeriesIsNotConverged) {
  // Formerly "...AndErrsLow": the error was that of the coarsest 16-block level, below the true
  // one. It is now extrapolated (and may land on either side of the true error at 5 tau_int),
  // but never below that level's error, which remains the reported level.
  const double a = 0.99;  // tau_int ~ 100 samples, series of 5 tau_int
  const std::size_t n = 512;
  for (std::uint64_t seed : {21, 22, 23}) {
    const std::vector<double> x = ar1(a, n, seed);
    const BlockAverage b = block_average(x);
    EXPECT_FALSE(b.converged) << "seed " << seed;
    EXPECT_EQ(b.method, BlockMethod::extrapolated);
    EXPECT_EQ(b.n_blocks, 16u);  // the coarsest level with min_blocks blocks
    const std::vector<BlockLevel> levels = blocking_levels(x);
    EXPECT_EQ(levels[5].n_blocks, 16u);
    EXPECT_GE(b.std_error, levels[5].std_error);
    EXPECT_DOUBLE_EQ(b.tau_int, 0.5 * std::pow(b.std_error / levels[0].std_error, 2));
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

TEST(BlockAverage, VeryShortSeriesFallBackToTheCoarsestLevel) {
  // 10 samples: levels of 10, 5 and 2 blocks, only two with 4..64 blocks, too few to fit.
  const BlockAverage b = block_average(ar1(0.5, 10, 7));
  EXPECT_EQ(b.method, BlockMethod::coarsest);
  EXPECT_FALSE(b.converged);
  EXPECT_EQ(b.n_blocks, 10u);
  EXPECT_EQ(block_average(std::vector<double>{3.0}).method, BlockMethod::coarsest);
  EXPECT_EQ(block_average(std::vector<double>(1000, 0.8)).method, BlockMethod::plateau);
}

// --- ensembles of short correlated series ------------------------------------------------
//
// For each series: SE_est / SE_exact (exact finite-N error), whether |mean - 0| <= 2 SE_est
// (coverage; ~95 % for a correct Gaussian error), and `converged`; for the new estimate and for
// the rule of earlier versions (Lee's level if it has >= 16 blocks, else the coarsest level
// with 16 blocks), recomputed here from blocking_levels().

/// Exact variance of the mean of n samples of the AR(1) above (unit innovations).
double ar1_exact_variance(double a, std::size_t n) {
  const double m = static_cast<double>(n);
  return 1.0 / (1.0 - a * a) / m *
         ((1.0 + a) / (1.0 - a) - 2.0 * a * (1.0 - std::pow(a, m)) / (m * (1.0 - a) * (1.0 - a)));
}

/// A fast and a slow AR(1), variance 1 - slow_share and slow_share.
struct Mixture {
  double fast = 0.8, slow = 0.995, slow_share = 0.25;
  double tau_int() const {
    return (1.0 - slow_share) * (1.0 + fast) / (2.0 * (1.0 - fast)) +
           slow_share * (1.0 + slow) / (2.0 * (1.0 - slow));
  }
  std::vector<double> series(std::size_t n, std::uint64_t seed) const {
    std::vector<double> x = ar1(fast, n, seed);
    const std::vector<double> y = ar1(slow, n, seed + 1000003);
    const double kf = std::sqrt((1.0 - slow_share) * (1.0 - fast * fast));
    const double ks = std::sqrt(slow_share * (1.0 - slow * slow));
    for (std::size_t i = 0; i < n; ++i) x[i] = kf * x[i] + ks * y[i];
    return x;
  }
  double exact_std_error(std::size_t n) const {
    return std::sqrt((1.0 - slow_share) * (1.0 - fast * fast) * ar1_exact_variance(fast, n) +
                     slow_share * (1.0 - slow * slow) * ar1_exact_variance(slow, n));
  }
};

/// The rule of earlier versions, from the levels.
struct OldRule {
  double std_error = 0.0;
  std::size_t n_blocks = 0, block_size = 0;
  bool converged = false;
};

OldRule old_rule(std::span<const double> x) {
  const std::vector<BlockLevel> levels = blocking_levels(x);
  const double naive = levels.front().std_error;
  const double n = static_cast<double>(x.size());
  std::size_t j = 0;
  while (j < levels.size() &&
         !(std::pow(static_cast<double>(levels[j].block_size), 3) >
           2.0 * n * std::pow(levels[j].std_error / naive, 4)))
    ++j;
  OldRule r;
  r.converged = j < levels.size() && levels[j].n_blocks >= 16;
  if (!r.converged) {
    j = 0;
    while (j + 1 < levels.size() && levels[j + 1].n_blocks >= 16) ++j;
  }
  r.std_error = levels[j].std_error;
  r.n_blocks = levels[j].n_blocks;
  r.block_size = levels[j].block_size;
  return r;
}

struct Tally {
  int runs = 0;
  double ratio = 0.0, covered = 0.0, converged = 0.0;
  void add(double se, double exact, double mean, bool conv) {
    ++runs;
    ratio += se / exact;
    covered += std::abs(mean) <= 2.0 * se;
    converged += conv;
  }
  double mean_ratio() const { return runs ? ratio / runs : 0.0; }
  double coverage() const { return runs ? covered / runs : 0.0; }
  double converged_fraction() const { return runs ? converged / runs : 0.0; }
};

struct EnsembleResult {
  Tally old_rule, new_rule;
  Tally extrapolated_converged;  // new: converged by extrapolation (not by Lee's level)
  Tally lee_converged;           // old = new: converged by Lee's level
  int changed_lee_results = 0;   // series where Lee's level held but the result differs
};

template <class Generate>
EnsembleResult ensemble(const Generate& generate, double exact, int runs, std::uint64_t seed0) {
  EnsembleResult r;
  for (int k = 0; k < runs; ++k) {
    const std::vector<double> x = generate(seed0 + static_cast<std::uint64_t>(k));
    const BlockAverage b = block_average(x);
    const OldRule o = old_rule(x);
    r.old_rule.add(o.std_error, exact, b.mean, o.converged);
    r.new_rule.add(b.std_error, exact, b.mean, b.converged);
    if (b.converged && b.method == BlockMethod::extrapolated)
      r.extrapolated_converged.add(b.std_error, exact, b.mean, true);
    if (o.converged) {
      r.lee_converged.add(b.std_error, exact, b.mean, true);
      r.changed_lee_results += !(b.method == BlockMethod::plateau && b.converged &&
                                 b.std_error == o.std_error && b.n_blocks == o.n_blocks &&
                                 b.block_size == o.block_size);
    }
  }
  return r;
}

void print(const char* name, double n_over_tau, const EnsembleResult& r) {
  std::printf("%-9s N/tau %5.0f | old ratio %.2f cov %.2f conv %.2f | new ratio %.2f cov %.2f"
              " conv %.2f | extrapolated+converged %3d: ratio %.2f cov %.2f\n",
              name, n_over_tau, r.old_rule.mean_ratio(), r.old_rule.coverage(),
              r.old_rule.converged_fraction(), r.new_rule.mean_ratio(), r.new_rule.coverage(),
              r.new_rule.converged_fraction(), r.extrapolated_converged.runs,
              r.extrapolated_converged.mean_ratio(), r.extrapolated_converged.coverage());
}

struct Ar1Case {
  double a;
  double n_over_tau;
  int runs;
};

/// AR(1) ensembles, computed once and shared by the tests below.
const std::vector<std::pair<Ar1Case, EnsembleResult>>& ar1_ensembles() {
  static const std::vector<std::pair<Ar1Case, EnsembleResult>> table = [] {
    std::vector<std::pair<Ar1Case, EnsembleResult>> t;
    const Ar1Case cases[] = {{0.98, 20, 400},  {0.98, 30, 400},  {0.98, 50, 600},
                             {0.98, 100, 400}, {0.98, 200, 400}, {0.98, 1000, 60},
                             {0.995, 30, 150}, {0.995, 50, 300}, {0.995, 100, 250},
                             {0.995, 200, 100}};
    for (const Ar1Case& c : cases) {
      const double tau = (1.0 + c.a) / (2.0 * (1.0 - c.a));
      const auto n = static_cast<std::size_t>(c.n_over_tau * tau);
      const auto generate = [&](std::uint64_t seed) { return ar1(c.a, n, seed); };
      t.emplace_back(c, ensemble(generate, std::sqrt(ar1_exact_variance(c.a, n)), c.runs,
                                 static_cast<std::uint64_t>(1000 * c.n_over_tau) + 7));
      print(c.a == 0.98 ? "a=0.98" : "a=0.995", c.n_over_tau, t.back().second);
    }
    return t;
  }();
  return table;
}

std::string label(const Ar1Case& c) {
  return "a = " + std::to_string(c.a) + ", N/tau " + std::to_string(int(c.n_over_tau));
}

TEST(BlockAverage, ShortAr1SeriesGetAnUnbiasedError) {
  // N / tau_int = 50-200: the extrapolated error is unbiased within 10 % and covers >= 90 %
  // (pooled; >= 88 % in each ensemble of 250-600 series, allowing for their sampling noise of
  // ~1.5 %), where the old rule read 10-20 % low at 50-100.
  Tally pooled;
  for (const auto& [c, r] : ar1_ensembles()) {
    if (c.n_over_tau < 50 || c.n_over_tau > 200) continue;
    EXPECT_NEAR(r.new_rule.mean_ratio(), 1.0, 0.1) << label(c);
    EXPECT_GE(r.new_rule.coverage(), 0.88) << label(c);
    pooled.runs += r.new_rule.runs;
    pooled.covered += r.new_rule.covered;
    if (c.n_over_tau <= 100) {
      EXPECT_LT(r.old_rule.mean_ratio(), 0.92) << label(c);
    }
  }
  EXPECT_GE(pooled.coverage(), 0.9);
}

TEST(BlockAverage, ConvergedShortSeriesAreWellEstimated) {
  // Series flagged converged by extrapolation, N / tau_int = 100-200: unbiased within 10 %
  // (up to 15 % above at 200, where the series that Lee's rule did not take are those whose
  // error happens to read high) and >= 90 % coverage (pooled; >= 85 % per ensemble of
  // 50-350). At 50 the flag prefers series whose error reads low, as Lee's own flag does near
  // its limit (at 200 its converged series read ~0.8 with ~88 % coverage): required there
  // ratio >= 0.75 and coverage >= 0.8.
  Tally pooled;
  for (const auto& [c, r] : ar1_ensembles()) {
    if (c.n_over_tau < 50 || c.n_over_tau > 200) continue;
    const Tally& t = r.extrapolated_converged;
    ASSERT_GE(t.runs, 20) << label(c);
    if (c.n_over_tau >= 100) {
      EXPECT_GE(t.mean_ratio(), 0.9) << label(c);
      EXPECT_LE(t.mean_ratio(), 1.15) << label(c);
      EXPECT_GE(t.coverage(), 0.85) << label(c);
      pooled.runs += t.runs;
      pooled.covered += t.covered;
    } else {
      EXPECT_GE(t.mean_ratio(), 0.75) << label(c);
      EXPECT_GE(t.coverage(), 0.8) << label(c);
    }
  }
  EXPECT_GE(pooled.coverage(), 0.9);
}

TEST(BlockAverage, ConvergenceNeedsFiftyCorrelationTimes) {
  for (const auto& [c, r] : ar1_ensembles()) {
    const double f = r.new_rule.converged_fraction();
    if (c.n_over_tau <= 20) {
      EXPECT_LE(f, 0.15) << label(c);
    } else if (c.n_over_tau <= 30) {
      EXPECT_LE(f, 0.3) << label(c);  // not in most runs
    } else if (c.n_over_tau <= 50) {
      EXPECT_GE(f, 0.35) << label(c);
    } else if (c.n_over_tau < 1000) {
      EXPECT_GE(f, 0.7) << label(c);
    } else {
      EXPECT_EQ(f, 1.0) << label(c);
    }
    EXPECT_GE(f, r.old_rule.converged_fraction()) << label(c);
  }
}

TEST(BlockAverage, LeesLevelIsKeptWheneverItHasSixteenBlocks) {
  for (const auto& [c, r] : ar1_ensembles()) {
    EXPECT_EQ(r.changed_lee_results, 0) << label(c);
    if (c.n_over_tau >= 1000) {
      EXPECT_EQ(r.lee_converged.runs, r.new_rule.runs);  // all series long enough for Lee
    }
  }
}

TEST(BlockAverage, SlowModeMixture) {
  // 75 % of the variance in a fast AR(1) (tau 4.5), 25 % in a slow one (tau 200), which holds
  // 94 % of the error: tau_int = 53, and N / tau_slow = N / tau_int / 3.7. With N / tau_slow
  // below ~10 the slow mode can hide in the noise of the coarse levels, and both Lee's rule and
  // the extrapolation may then call a series converged with too small an error (measured: see
  // the header). Here: the new error covers better than the old one at every length, and once
  // the slow mode is sampled ~50 times (N / tau_int = 200) the extrapolated converged series
  // are well estimated.
  const Mixture mix;
  for (const double n_over_tau : {50.0, 100.0, 200.0}) {
    const auto n = static_cast<std::size_t>(n_over_tau * mix.tau_int());
    const auto generate = [&](std::uint64_t seed) { return mix.series(n, seed); };
    const EnsembleResult r = ensemble(generate, mix.exact_std_error(n), 300,
                                      static_cast<std::uint64_t>(77 * n_over_tau));
    print("mixture", n_over_tau, r);
    EXPECT_EQ(r.changed_lee_results, 0);
    EXPECT_GE(r.new_rule.coverage(), r.old_rule.coverage()) << n_over_tau;
    EXPECT_GE(r.new_rule.coverage(), 0.8) << n_over_tau;
    EXPECT_GT(r.new_rule.mean_ratio(), r.old_rule.mean_ratio()) << n_over_tau;
    if (n_over_tau >= 200) {
      ASSERT_GE(r.extrapolated_converged.runs, 20);
      EXPECT_NEAR(r.extrapolated_converged.mean_ratio(), 1.0, 0.15);
      EXPECT_GE(r.extrapolated_converged.coverage(), 0.9);
    }
  }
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

// The stop rule: converged errors at their targets, and the band's P^p balancing the wall's
// load (a packing still dilating has neither a steady phi nor a balanced band).
TEST(StopRule, NeedsTheTargetsAndTheBandInPressureBalance) {
  auto value = [](double mean, double err) {
    BlockAverage b;
    b.mean = mean;
    b.std_error = err;
    b.converged = true;
    return b;
  };
  Summary s;
  s.steady = true;
  s.values["mu"] = value(0.4, 0.004);
  s.values["phi"] = value(0.78, 0.0008);
  const std::map<std::string, double> targets = {{"mu", 0.005}, {"phi", 0.001}};
  EXPECT_TRUE(targets_reached(s, targets));  // no pressures recorded: errors only
  s.values["cell.normal_stress_top"] = value(1.0, 0.01);
  s.values["pressure"] = value(1.09, 0.02);
  EXPECT_TRUE(targets_reached(s, targets));
  s.values["pressure"] = value(1.11, 0.02);
  EXPECT_FALSE(targets_reached(s, targets));
  s.values["pressure"] = value(0.89, 0.02);
  EXPECT_FALSE(targets_reached(s, targets));
  EXPECT_TRUE(targets_reached(s, targets, 0.15));
  s.values["pressure"] = value(std::nan(""), 0.02);
  EXPECT_FALSE(targets_reached(s, targets, 0.15));
  s.values["pressure"] = value(1.0, 0.02);
  s.values["phi"].std_error = 0.0011;
  EXPECT_FALSE(targets_reached(s, targets));
  s.values["phi"].std_error = 0.0009;
  s.values["phi"].converged = false;
  EXPECT_FALSE(targets_reached(s, targets));
}

}  // namespace
}  // namespace densus
