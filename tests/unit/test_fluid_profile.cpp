// Unit tests of the fluid profile solver (Supplemental Material, "Solving the two-phase
// hydrodynamics model"): Couette flow, the analytic double integral of a force density with its
// convergence order, momentum and energy balance, the memory average, the sign convention, and
// the semi-implicit (Newton) solve: one solve for held grains, convergence where the paper's
// explicit fixed point diverges, for any memory and any profile_every.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <vector>

#include "engine/fluid_profile.hpp"
#include "engine/units.hpp"

namespace densus {
namespace {

// A gap that is not [0, 1], so offsets and scalings are exercised.
constexpr double kLx = 20.0;
constexpr double kYb = -3.2;
constexpr double kYt = 17.8;
constexpr double kH = kYt - kYb;
constexpr double kEta = 7.0;
constexpr double kVb = -0.3;
constexpr double kVt = 0.9;

FluidParams params(int n_slabs, int every = 1, int memory = 1,
                   ProfileScheme scheme = ProfileScheme::semi_implicit) {
  FluidParams p;
  p.viscosity = kEta;
  p.scheme = scheme;
  p.profile_every = every;
  p.profile_memory = memory;
  p.n_slabs = n_slabs;
  return p;
}

double couette(double y) { return kVb + (kVt - kVb) * (y - kYb) / kH; }

/// A force density F(y) with its antiderivative (for exact slab integrals) and the analytic
/// no-slip solution of eta u'' = F and its derivative.
struct Forcing {
  std::function<double(double)> antiderivative;  // of F, in y' = y - y_b
  std::function<double(double)> u;               // analytic profile, in y
  std::function<double(double)> du;              // analytic du/dy, in y
};

Forcing uniform(double f0) {
  return {[f0](double yp) { return f0 * yp; },
          [f0](double y) {
            const double yp = y - kYb;
            return couette(y) + f0 / (2 * kEta) * (yp * yp - kH * yp);
          },
          [f0](double y) { return (kVt - kVb) / kH + f0 / (2 * kEta) * (2 * (y - kYb) - kH); }};
}

// F = A sin(2 pi y'/H) + B cos(pi y'/H).
Forcing sinusoidal(double a, double b) {
  const double k1 = 2 * pi / kH, k2 = pi / kH;
  return {[=](double yp) { return -a / k1 * std::cos(k1 * yp) + b / k2 * std::sin(k2 * yp); },
          [=](double y) {
            const double yp = y - kYb;
            return couette(y) - a / (kEta * k1 * k1) * std::sin(k1 * yp) -
                   b / (kEta * k2 * k2) * (std::cos(k2 * yp) - 1 + 2 * yp / kH);
          },
          [=](double y) {
            const double yp = y - kYb;
            return (kVt - kVb) / kH - a / (kEta * k1) * std::cos(k1 * yp) -
                   b / (kEta * k2 * k2) * (-k2 * std::sin(k2 * yp) + 2 / kH);
          }};
}

/// Deposits one step of a force density as grain forces: slab j receives lx int_slab F dy.
void deposit_density(FluidProfile& f, const Forcing& forcing) {
  const double dy = f.slab_width();
  for (int j = 0; j < f.n_slabs(); ++j)
    f.deposit_slab(j,
                   kLx * (forcing.antiderivative((j + 1) * dy) - forcing.antiderivative(j * dy)));
}

/// Max |u - u_exact| over many heights (nodes, midpoints and in between).
double max_velocity_error(const FluidProfile& f, const Forcing& forcing) {
  double err = 0.0;
  for (int i = 0; i <= 4000; ++i) {
    const double y = kYb + kH * i / 4000.0;
    err = std::max(err, std::abs(f.velocity(y) - forcing.u(y)));
  }
  return err;
}

TEST(FluidProfile, RejectsInconsistentParameters) {
  FluidParams p = params(10);
  p.viscosity = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = params(-1);
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = params(0);
  p.slab_height = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = params(10, 0);
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = params(10, 1, 0);
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_THROW(FluidProfile(params(10), kLx, 1.0, 1.0, 0, 0), std::invalid_argument);
}

TEST(FluidProfile, DefaultsAreTheConvergingSchemeOnSlabsOfAThirdOfD) {
  const FluidParams d;
  EXPECT_EQ(d.scheme, ProfileScheme::semi_implicit);
  EXPECT_EQ(d.profile_every, 1);
  EXPECT_EQ(d.profile_memory, 1);
  EXPECT_EQ(d.slabs_for(kH), 63);   // 21 d / (d/3)
  EXPECT_EQ(d.slabs_for(0.5), 4);   // at least 4
  FluidParams fixed = d;
  fixed.n_slabs = 17;
  EXPECT_EQ(fixed.slabs_for(kH), 17);
  FluidParams q = d;
  q.viscosity = kEta;
  EXPECT_EQ(FluidProfile(q, kLx, kYb, kYt, kVb, kVt).n_slabs(), 63);
  const FluidParams paper = FluidParams::paper(kEta);  // SM: 200 steps a solve, 10^4 in memory
  EXPECT_EQ(paper.scheme, ProfileScheme::explicit_paper);
  EXPECT_EQ(paper.profile_every, 200);
  EXPECT_EQ(paper.profile_memory, 10000);
  EXPECT_NO_THROW(paper.validate());
}

TEST(FluidProfile, SlabOfClampsToTheGap) {
  FluidProfile f(params(10), kLx, kYb, kYt, kVb, kVt);
  EXPECT_EQ(f.slab_of(kYb - 5.0), 0);
  EXPECT_EQ(f.slab_of(kYb), 0);
  EXPECT_EQ(f.slab_of(kYb + 0.15 * kH), 1);
  EXPECT_EQ(f.slab_of(kYt), 9);
  EXPECT_EQ(f.slab_of(kYt + 5.0), 9);
}

TEST(FluidProfile, ZeroForceIsExactCouette) {
  FluidProfile f(params(16, 5, 3), kLx, kYb, kYt, kVb, kVt);
  const double rate = (kVt - kVb) / kH;
  for (int solve = 0; solve <= 4; ++solve) {  // before the first solve, then after each
    for (int i = 0; i <= 100; ++i) {
      const double y = kYb + kH * i / 100.0;
      EXPECT_NEAR(f.velocity(y), couette(y), 1e-15);
      EXPECT_NEAR(f.shear_rate(y), rate, 1e-15);
      EXPECT_NEAR(f.fluid_shear_stress(y), kEta * rate, 1e-14);
    }
    EXPECT_DOUBLE_EQ(f.velocity(kYb - 1.0), kVb);  // the wall velocity outside the gap
    EXPECT_DOUBLE_EQ(f.velocity(kYt + 1.0), kVt);
    EXPECT_NEAR(f.wall_shear_stress_bottom(), kEta * rate, 1e-14);
    EXPECT_NEAR(f.wall_shear_stress_top(), kEta * rate, 1e-14);
    EXPECT_NEAR(f.mean_fluid_shear_stress(), kEta * rate, 1e-14);
    EXPECT_NEAR(f.dissipated_power(), kEta * rate * rate * kH, 1e-14);  // eta gamma_dot^2 H
    for (int s = 0; s < 5; ++s) EXPECT_EQ(f.end_step(), s == 4);
  }
  EXPECT_EQ(f.solves(), 5);
}

TEST(FluidProfile, UniformForceExactAtNodesSecondOrderBetween) {
  const Forcing forcing = uniform(0.013);
  double previous = 0.0;
  for (int n : {8, 16, 32, 64, 128}) {
    FluidProfile f(params(n), kLx, kYb, kYt, kVb, kVt);
    deposit_density(f, forcing);
    ASSERT_TRUE(f.end_step());
    for (int j = 0; j <= n; ++j)
      EXPECT_NEAR(f.velocity(f.node_y(j)), forcing.u(f.node_y(j)), 1e-14) << "node " << j;
    // Linear interpolation of a parabola: max error F0 dy^2/(8 eta), at slab centres.
    const double dy = f.slab_width();
    double err = 0.0;
    for (int j = 0; j < n; ++j) {
      const double y = f.node_y(j) + 0.5 * dy;
      err = std::max(err, std::abs(f.velocity(y) - forcing.u(y)));
    }
    EXPECT_NEAR(err, 0.013 * dy * dy / (8 * kEta), 1e-15);
    EXPECT_LE(max_velocity_error(f, forcing), err + 1e-15);
    if (previous > 0) {
      const double order = std::log2(previous / err);
      std::printf("[ uniform  ] n_slabs %4d  max error %.3e  order %.4f\n", n, err, order);
      EXPECT_NEAR(order, 2.0, 0.01);
    }
    previous = err;
  }
}

TEST(FluidProfile, SinusoidalForceConvergesAtSecondOrder) {
  const Forcing forcing = sinusoidal(0.02, -0.015);
  double prev_u = 0, prev_tau = 0, prev_gamma = 0;
  // Gamma_fluid of the analytic profile, by a fine midpoint sum.
  double gamma_exact = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double du = forcing.du(kYb + kH * (i + 0.5) / 200000);
    gamma_exact += kEta * du * du * kH / 200000;
  }
  for (int n : {16, 32, 64, 128, 256}) {
    FluidProfile f(params(n), kLx, kYb, kYt, kVb, kVt);
    deposit_density(f, forcing);
    ASSERT_TRUE(f.end_step());
    const double err_u = max_velocity_error(f, forcing);
    const double err_tau = std::max(std::abs(f.wall_shear_stress_bottom() - kEta * forcing.du(kYb)),
                                    std::abs(f.wall_shear_stress_top() - kEta * forcing.du(kYt)));
    const double err_gamma = std::abs(f.dissipated_power() - gamma_exact);
    if (prev_u > 0) {
      const double order_u = std::log2(prev_u / err_u);
      const double order_tau = std::log2(prev_tau / err_tau);
      const double order_gamma = std::log2(prev_gamma / err_gamma);
      std::printf(
          "[ sinusoid ] n_slabs %4d  |du| %.3e (order %.3f)  |dtau_wall| %.3e (order %.3f)"
          "  |dGamma| %.3e (order %.3f)\n",
          n, err_u, order_u, err_tau, order_tau, err_gamma, order_gamma);
      EXPECT_NEAR(order_u, 2.0, 0.05);
      EXPECT_NEAR(order_tau, 2.0, 0.05);
      EXPECT_NEAR(order_gamma, 2.0, 0.05);
    }
    prev_u = err_u;
    prev_tau = err_tau;
    prev_gamma = err_gamma;
  }
  EXPECT_LT(prev_u, 1e-5 * 0.02 * kH * kH / kEta);
}

TEST(FluidProfile, WallsCarryTheForceOnTheGrains) {
  // Momentum: tau_top - tau_bottom = int F dy = (sum of grain forces)/lx, exactly.
  FluidProfile f(params(24), kLx, kYb, kYt, kVb, kVt);
  double total = 0.0;
  for (int j = 0; j < 24; ++j) {
    const double fx = 0.3 * std::sin(1.7 * j) + 0.05;
    f.deposit_slab(j, fx);
    total += fx;
  }
  f.deposit(kYb - 1.0, 0.2);  // outside the gap: goes to the edge slab, not lost
  total += 0.2;
  ASSERT_TRUE(f.end_step());
  EXPECT_NEAR(f.wall_shear_stress_top() - f.wall_shear_stress_bottom(), total / kLx, 1e-15);
}

TEST(FluidProfile, DiscreteEnergyLedgerIsExact) {
  // tau_top V_top - tau_bottom V_bottom = Gamma_fluid + sum_j ubar_j I_j for one solved profile.
  FluidProfile f(params(20), kLx, kYb, kYt, kVb, kVt);
  std::vector<double> impulse(20);
  for (int j = 0; j < 20; ++j) {
    const double fx = 0.4 * std::cos(0.9 * j) - 0.1;
    f.deposit_slab(j, fx);
    impulse[j] = fx / kLx;
  }
  ASSERT_TRUE(f.end_step());
  double coupling = 0.0;  // power given by the fluid to the grains, sum ubar_j I_j
  for (int j = 0; j < 20; ++j)
    coupling += f.velocity(f.node_y(j) + 0.5 * f.slab_width()) * impulse[j];
  const double wall_power = f.wall_shear_stress_top() * kVt - f.wall_shear_stress_bottom() * kVb;
  EXPECT_NEAR(wall_power, f.dissipated_power() + coupling, 1e-14);
  EXPECT_GT(f.dissipated_power(), 0.0);
}

TEST(FluidProfile, AveragesDepositsOverProfileEvery) {
  const Forcing forcing = sinusoidal(0.02, 0.01);
  FluidProfile once(params(16), kLx, kYb, kYt, kVb, kVt);
  deposit_density(once, forcing);
  ASSERT_TRUE(once.end_step());

  // Four steps whose deposits are 0.5, 1.5, 0, 2 times the density average to it.
  FluidProfile f(params(16, 4), kLx, kYb, kYt, kVb, kVt);
  const double weights[4] = {0.5, 1.5, 0.0, 2.0};
  const double dy = f.slab_width();
  for (int s = 0; s < 4; ++s) {
    for (int j = 0; j < 16; ++j)
      f.deposit_slab(j,
                     weights[s] * kLx *
                         (forcing.antiderivative((j + 1) * dy) - forcing.antiderivative(j * dy)));
    EXPECT_EQ(f.end_step(), s == 3);
    if (s < 3) {
      EXPECT_NEAR(f.velocity(0.0), couette(0.0), 1e-15);  // nothing solved yet
    }
  }
  for (int j = 0; j <= 16; ++j)
    EXPECT_NEAR(f.velocity(f.node_y(j)), once.velocity(once.node_y(j)), 1e-15);
}

TEST(FluidProfile, MemoryIsARunningMeanOfTheLastProfiles) {
  // After a step change, the profile in use moves linearly and reaches the new solution after
  // exactly profile_memory solves: (1 - k/M) old + (k/M) new.
  constexpr int kM = 40, kN = 16;
  const Forcing a = sinusoidal(0.02, -0.01), b = uniform(-0.03);
  FluidProfile f(params(kN, 3, kM), kLx, kYb, kYt, kVb, kVt);
  auto solve = [&](const Forcing& forcing) {
    for (int s = 0; s < 3; ++s) {
      deposit_density(f, forcing);
      f.end_step();
    }
  };
  // Reference solutions, M = 1.
  auto solution = [&](const Forcing& forcing) {
    FluidProfile g(params(kN), kLx, kYb, kYt, kVb, kVt);
    deposit_density(g, forcing);
    g.end_step();
    std::vector<double> u;
    for (int j = 0; j <= kN; ++j) u.push_back(g.velocity(g.node_y(j)));
    u.push_back(g.wall_shear_stress_bottom());
    u.push_back(g.wall_shear_stress_top());
    return u;
  };
  std::vector<double> start;  // Couette
  for (int j = 0; j <= kN; ++j) start.push_back(couette(f.node_y(j)));
  start.push_back(kEta * (kVt - kVb) / kH);
  start.push_back(kEta * (kVt - kVb) / kH);
  const std::vector<double> ua = solution(a), ub = solution(b);
  auto expect_mix = [&](const std::vector<double>& from, const std::vector<double>& to, int k) {
    const double w = std::min(k, kM) / static_cast<double>(kM);
    for (int j = 0; j <= kN; ++j)
      ASSERT_NEAR(f.velocity(f.node_y(j)), (1 - w) * from[j] + w * to[j], 1e-14)
          << "after " << k << " solves, node " << j;
    ASSERT_NEAR(f.wall_shear_stress_bottom(), (1 - w) * from[kN + 1] + w * to[kN + 1], 1e-14);
    ASSERT_NEAR(f.wall_shear_stress_top(), (1 - w) * from[kN + 2] + w * to[kN + 2], 1e-14);
  };
  for (int k = 1; k <= kM + 15; ++k) {
    solve(a);
    expect_mix(start, ua, k);
  }
  for (int k = 1; k <= 2 * kM + 7; ++k) {
    solve(b);
    expect_mix(ua, ub, k);
  }
  f.reset_to_couette();
  expect_mix(start, start, 0);
}

TEST(FluidProfile, RunningSumDoesNotDrift) {
  // 10^5 solves of varying forcing: the memory mean equals the direct mean of the last M.
  constexpr int kM = 7, kN = 8;
  FluidProfile f(params(kN, 1, kM), kLx, kYb, kYt, kVb, kVt);
  FluidProfile single(params(kN), kLx, kYb, kYt, kVb, kVt);
  std::vector<std::vector<double>> last;
  for (int s = 0; s < 100000; ++s) {
    for (int j = 0; j < kN; ++j) {
      const double fx = 1e3 * std::sin(0.37 * s + 1.3 * j) + (s % 11 == 0 ? 1e5 : 0.0);
      f.deposit_slab(j, fx);
      single.deposit_slab(j, fx);
    }
    f.end_step();
    single.end_step();
    std::vector<double> u;
    for (int j = 0; j <= kN; ++j) u.push_back(single.velocity(single.node_y(j)));
    last.push_back(u);
    if (last.size() > kM) last.erase(last.begin());
  }
  for (int j = 0; j <= kN; ++j) {
    double mean = 0.0;
    for (const auto& u : last) mean += u[j] / kM;
    EXPECT_NEAR(f.velocity(f.node_y(j)), mean, 1e-12 * 1e5);
  }
}

TEST(FluidProfile, FollowsTheGapInReducedCoordinate) {
  FluidProfile f(params(16), kLx, kYb, kYt, kVb, kVt);
  deposit_density(f, sinusoidal(0.02, 0.01));
  f.end_step();
  std::vector<double> before;
  for (int j = 0; j <= 16; ++j) before.push_back(f.velocity(f.node_y(j)));
  f.set_walls(kYb + 1.0, kYt + 3.0, kVb, kVt);  // the gap moves and widens
  for (int j = 0; j <= 16; ++j) EXPECT_NEAR(f.velocity(f.node_y(j)), before[j], 1e-15);
  EXPECT_NEAR(f.node_y(16), kYt + 3.0, 1e-14);
  EXPECT_DOUBLE_EQ(f.velocity(kYb + 1.0), kVb);
}

TEST(FluidCoupling, FluidIsSlowedTowardsGrainsAtRest) {
  // The sign convention, decided by physics: a uniform bed of grains held at rest feels
  // f = c (u_f - 0) from the fluid (PRL Eq. 1) and the fluid feels -f, so the coupled steady
  // state is the Brinkman profile eta u'' = n c u, u = V sinh(kappa y')/sinh(kappa H), slower
  // than Couette. With the opposite sign it would be V sin(kappa y')/sin(kappa H), faster.
  constexpr int kN = 128;
  const double kappa = 2.0 / kH;
  const double n_c = kEta * kappa * kappa;  // number density x drag coefficient
  FluidProfile f(params(kN), kLx, kYb, kYt, 0.0, 1.0);
  const double c = n_c * kLx * f.slab_width();  // one grain per slab, at the slab centre
  for (int it = 0; it < 200; ++it) {
    for (int j = 0; j < kN; ++j) {
      const double y = f.node_y(j) + 0.5 * f.slab_width();
      f.deposit(y, c * (f.velocity(y) - 0.0));
    }
    f.end_step();
  }
  double err = 0.0;
  for (int j = 0; j <= kN; ++j) {
    const double yp = f.node_y(j) - kYb;
    err = std::max(
        err, std::abs(f.velocity(f.node_y(j)) - std::sinh(kappa * yp) / std::sinh(kappa * kH)));
  }
  EXPECT_LT(err, 1e-4);
  EXPECT_NEAR(f.velocity(0.5 * (kYb + kYt)), std::sinh(1.0) / std::sinh(2.0), 1e-4);
  EXPECT_LT(f.velocity(0.5 * (kYb + kYt)), 0.5);  // slower than Couette
}

/// A deterministic scatter of "grains": heights inside (and a few outside) the gap, forces,
/// drag coefficients and the fluid velocity each saw.
struct Grain {
  double y, fx, c, u_seen;
};
std::vector<Grain> scatter(int count, double c_scale) {
  std::vector<Grain> g;
  for (int i = 0; i < count; ++i) {
    const double s = std::fmod(0.618034 * i + 0.1, 1.0) * 1.1 - 0.05;  // some outside [0, 1]
    g.push_back({kYb + kH * s, 0.3 * std::sin(2.1 * i) + 0.02, c_scale * (1.0 + std::cos(i)),
                 0.4 * std::cos(0.7 * i)});
  }
  return g;
}
/// deposit_at() for a grain at height y, with the slab coordinate clamped to the gap.
void deposit_grain(FluidProfile& f, const Grain& g) {
  const double t = std::clamp((g.y - kYb) / f.slab_width(), 0.0, double(f.n_slabs()));
  const int slab = std::min(static_cast<int>(t), f.n_slabs() - 1);
  f.deposit_at(slab, t - slab, g.fx, g.c, g.u_seen);
}

TEST(FluidProfile, PowerToTheGrainsIsClosedAtTheirOwnHeights) {
  // Loads shared with the interpolation weights: tau_t V_t - tau_b V_b = Gamma_fluid +
  // sum_i u_f(y_i) f_i / L_x exactly, at any slab width (not only against slab centres).
  const std::vector<Grain> grains = scatter(300, 0.0);
  for (ProfileScheme scheme : {ProfileScheme::semi_implicit, ProfileScheme::explicit_paper}) {
    for (int n : {1, 3, 7, 40}) {
      FluidProfile f(params(n, 1, 1, scheme), kLx, kYb, kYt, kVb, kVt);
      double total = 0.0;
      for (const Grain& g : grains) {
        f.deposit(g.y, g.fx);
        total += g.fx;
      }
      ASSERT_TRUE(f.end_step());
      double to_grains = 0.0;
      for (const Grain& g : grains) to_grains += f.velocity(g.y) * g.fx / kLx;
      const double wall = f.wall_shear_stress_top() * kVt - f.wall_shear_stress_bottom() * kVb;
      EXPECT_NEAR(wall, f.dissipated_power() + to_grains, 1e-13) << n << " slabs";
      EXPECT_NEAR(f.wall_shear_stress_top() - f.wall_shear_stress_bottom(), total / kLx, 1e-14);
    }
  }
}

TEST(FluidProfile, SlabMomentsDepositWhatTheKicksWouldOneByOne) {
  // FluidCoupling sums each grain's kicks while it stays in one slab and deposits the moments:
  // the node sums, hence the solved profile and the wall stresses, must be those of the kicks
  // deposited one by one, up to round-off.
  const int n = 7, slab = 3;
  FluidProfile one_by_one(params(n), kLx, kYb, kYt, kVb, kVt), moments = one_by_one;
  FluidProfile::SlabMoments m;
  for (int k = 0; k < 50; ++k) {
    const double frac = std::fmod(0.618034 * k, 1.0), f = 0.3 * std::sin(1.3 * k) + 0.05;
    const double c = 2.0 + std::cos(0.9 * k), u = 0.4 * std::cos(0.7 * k);
    one_by_one.deposit_at(slab, frac, f, c, u);
    m.force += f;
    m.force_frac += f * frac;
    m.drag_u += c * u;
    m.drag_u_frac += c * u * frac;
    m.drag += c;
    m.drag_frac += c * frac;
    m.drag_frac2 += c * frac * frac;
  }
  moments.deposit_moments(slab, m);
  const std::vector<double> a = one_by_one.state().at("sums"), b = moments.state().at("sums");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-13 * 150) << k;
  ASSERT_TRUE(one_by_one.end_step());
  ASSERT_TRUE(moments.end_step());
  for (int j = 0; j <= n; ++j)
    EXPECT_NEAR(one_by_one.node_velocity(j), moments.node_velocity(j), 1e-13) << j;
  EXPECT_NEAR(one_by_one.wall_shear_stress_top(), moments.wall_shear_stress_top(), 1e-13);
  EXPECT_NEAR(one_by_one.wall_shear_stress_bottom(), moments.wall_shear_stress_bottom(), 1e-13);
}

TEST(FluidProfile, WithoutDragTheTwoSchemesSolveTheSameProfile) {
  const Forcing forcing = sinusoidal(0.02, -0.015);
  FluidProfile a(params(32, 2, 3), kLx, kYb, kYt, kVb, kVt);
  FluidProfile b(params(32, 2, 3, ProfileScheme::explicit_paper), kLx, kYb, kYt, kVb, kVt);
  for (int step = 0; step < 10; ++step) {
    deposit_density(a, forcing);
    deposit_density(b, forcing);
    a.end_step();
    b.end_step();
  }
  for (int j = 0; j <= 32; ++j)
    EXPECT_NEAR(a.velocity(a.node_y(j)), b.velocity(b.node_y(j)), 1e-15);
  EXPECT_NEAR(a.wall_shear_stress_bottom(), b.wall_shear_stress_bottom(), 1e-15);
  EXPECT_NEAR(a.wall_shear_stress_top(), b.wall_shear_stress_top(), 1e-15);
}

TEST(FluidProfile, LinearisedLoadsCarryMomentumAndEnergyExactly) {
  // semi_implicit solves with the loads f_i + c_i (u_new(y_i) - u_seen_i): the walls supply
  // them and the energy ledger closes with them, exactly. explicit_paper ignores c_i and u_i.
  const std::vector<Grain> grains = scatter(200, 0.05);
  for (ProfileScheme scheme : {ProfileScheme::semi_implicit, ProfileScheme::explicit_paper}) {
    for (int n : {1, 5, 24}) {
      FluidProfile f(params(n, 1, 1, scheme), kLx, kYb, kYt, kVb, kVt);
      for (const Grain& g : grains) deposit_grain(f, g);
      ASSERT_TRUE(f.end_step());
      const bool newton = scheme == ProfileScheme::semi_implicit;
      double load = 0.0, to_grains = 0.0;
      for (const Grain& g : grains) {
        const double u = f.velocity(g.y);
        const double q = g.fx + (newton ? g.c * (u - g.u_seen) : 0.0);
        load += q / kLx;
        to_grains += u * q / kLx;
      }
      EXPECT_NEAR(f.last_total_load(), load, 1e-14) << n << " slabs";
      EXPECT_NEAR(f.wall_shear_stress_top() - f.wall_shear_stress_bottom(), load, 1e-14);
      const double wall = f.wall_shear_stress_top() * kVt - f.wall_shear_stress_bottom() * kVb;
      EXPECT_NEAR(wall, f.dissipated_power() + to_grains, 1e-13) << n << " slabs";
    }
  }
}

/// A bed of grains held at rest, one per slab at the slab centre, each with drag coefficient
/// c = eta kappa^2 L_x dy (Brinkman length 1/kappa): it feels c (u_f - 0), and returns the
/// deviation max |u - u_ref| at the nodes. Runs `solves` solves of profile_every steps.
struct HeldBed {
  FluidProfile f;
  double c;
  HeldBed(const FluidParams& p, double kappa)
      : f(p, kLx, kYb, kYt, 0.0, 1.0), c(kEta * kappa * kappa * kLx * f.slab_width()) {}
  void step() {
    for (int j = 0; j < f.n_slabs(); ++j) {
      const double u = f.velocity(f.node_y(j) + 0.5 * f.slab_width());
      f.deposit_at(j, 0.5, c * (u - 0.0), c, u);
    }
    f.end_step();
  }
  std::vector<double> nodes() const {
    std::vector<double> u;
    for (int j = 0; j <= f.n_slabs(); ++j) u.push_back(f.velocity(f.node_y(j)));
    return u;
  }
};
double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

TEST(FluidProfile, SemiImplicitConvergesInOneSolveForHeldGrains) {
  // Brinkman bed with a Brinkman length H/20: the explicit gain G = (kappa H/pi)^2 ~ 40. Held
  // grains respond with exactly their drag coefficients, so the first solve is the fixed point.
  constexpr int kN = 128;
  const double kappa = 20.0 / kH;
  HeldBed bed(params(kN), kappa);
  const std::vector<double> start = bed.nodes();
  std::vector<std::vector<double>> solves;
  for (int k = 0; k < 6; ++k) {
    bed.step();
    solves.push_back(bed.nodes());
  }
  const std::vector<double>& fixed_point = solves.back();
  const double first = max_diff(solves[0], fixed_point), moved = max_diff(start, fixed_point);
  std::printf("[ held bed ] Couette -> fixed point %.3f; after 1 solve %.2e, 2 solves %.2e\n",
              moved, first, max_diff(solves[1], fixed_point));
  EXPECT_LT(first, 1e-13 * moved);
  double err = 0.0;
  for (int j = 0; j <= kN; ++j) {
    const double yp = bed.f.node_y(j) - kYb;
    err = std::max(err, std::abs(fixed_point[j] - std::sinh(kappa * yp) / std::sinh(kappa * kH)));
  }
  std::printf("[ held bed ] max |u - Brinkman| = %.2e (kappa dy = %.3f)\n", err, kappa * kH / kN);
  EXPECT_LT(err, 2e-3);  // the discretisation, O((kappa dy)^2)
}

TEST(FluidProfile, ExplicitSchemeNeedsAMemoryAboveTheGain) {
  // The same bed with the paper's fixed point: the gain G ~ 40 makes memories below it diverge
  // and a longer one converge only slowly, ringing (fluid_profile.hpp).
  constexpr int kN = 64;
  const double kappa = 20.0 / kH;
  HeldBed reference(params(kN), kappa);
  reference.step();
  const std::vector<double> fixed_point = reference.nodes();
  for (int memory : {1, 10, 200}) {
    HeldBed bed(params(kN, 1, memory, ProfileScheme::explicit_paper), kappa);
    double worst = 0.0;
    for (int k = 0; k < 400; ++k) {
      bed.step();
      worst = std::max(worst, max_diff(bed.nodes(), fixed_point));
      if (!(worst < 1e6)) break;
    }
    const double last = max_diff(bed.nodes(), fixed_point);
    std::printf("[ explicit ] memory %3d: after 400 solves max |u - u*| = %.2e (worst %.2e)\n",
                memory, last, worst);
    if (memory < 40)
      EXPECT_FALSE(worst < 1e3) << "memory " << memory;  // diverges
    else
      EXPECT_GT(last, 1e-3) << "memory " << memory;  // not converged after 2 memories
  }
}

TEST(FluidProfile, SemiImplicitIsStableForAnyMemoryAndProfileEvery) {
  // Held grains with an explicit gain ~ 10^3 and a Brinkman length of half a slab: each solve
  // is the fixed point, so the profile in use reaches it after exactly profile_memory solves,
  // moving linearly from Couette and never overshooting, for any memory and profile_every.
  constexpr int kN = 48;
  const double kappa = 100.0 / kH;
  HeldBed reference(params(kN), kappa);
  reference.step();
  const std::vector<double> fixed_point = reference.nodes();
  for (int memory : {1, 3, 50}) {
    for (int every : {1, 4}) {
      HeldBed bed(params(kN, every, memory), kappa);
      const std::vector<double> start = bed.nodes();  // Couette
      const double d0 = max_diff(start, fixed_point);
      for (int k = 1; k <= memory + 2; ++k) {
        for (int s = 0; s < every; ++s) bed.step();
        const double w = std::min(k, memory) / static_cast<double>(memory);
        std::vector<double> mix;
        for (int j = 0; j <= kN; ++j) mix.push_back((1 - w) * start[j] + w * fixed_point[j]);
        ASSERT_LT(max_diff(bed.nodes(), mix), 1e-12) << "memory " << memory << " every "
                                                      << every << " solve " << k;
        ASSERT_LE(max_diff(bed.nodes(), fixed_point), d0 + 1e-12);
      }
    }
  }
}

TEST(FluidProfile, SemiImplicitConvergesWhenTheGrainsFollowTheFluid) {
  // Grains that relax towards the fluid (v += beta (u - v) each step, i.e. m = c dt/beta)
  // respond less than their drag coefficient: each solve then under-corrects, but the coupled
  // state still contracts, for any memory and profile_every, at the mixture's own rate: the
  // grains' inertia n m against the fluid's viscosity, (n c/(eta k^2))/beta steps for mode k.
  // The steady state is Couette with the grains on it. On the way u stays within the walls'
  // and the grains' velocities up to the overshoot of the consistent drag matrix when the
  // Brinkman length is below the slab (kappa dy = 3 here; fluid_profile.hpp): < 3 % of V.
  constexpr int kN = 32;
  for (double kappa_h : {6.0, 100.0}) {  // explicit gains (kappa H/pi)^2 ~ 3.6 and ~ 10^3
    const double kappa = kappa_h / kH;
    for (double beta : {0.05, 1.0}) {
      for (int memory : {1, 5}) {
        for (int every : {1, 3}) {
          FluidProfile f(params(kN, every, memory), kLx, kYb, kYt, kVb, kVt);
          const double c = kEta * kappa * kappa * kLx * f.slab_width();
          std::vector<double> v(kN, 0.0);  // grains start at rest
          double first = 0.0, last = 0.0;
          for (int step = 0; step < 4000; ++step) {
            double err = 0.0;
            for (int j = 0; j < kN; ++j) {
              const double y = f.node_y(j) + 0.5 * f.slab_width();
              const double u = f.velocity(y);
              const double slack = (kappa_h < 10.0 ? 1e-12 : 0.03) * (kVt - kVb);
              ASSERT_GE(u, kVb - slack);  // grains start at 0, inside [kVb, kVt]
              ASSERT_LE(u, kVt + slack);
              err = std::max({err, std::abs(u - couette(y)), std::abs(v[j] - couette(y))});
              f.deposit_at(j, 0.5, c * (u - v[j]), c, u);
              v[j] += beta * (u - v[j]);
            }
            f.end_step();
            if (step == 0) first = err;
            ASSERT_TRUE(std::isfinite(err));
            last = err;
          }
          // Slowest mode: (kappa H/pi)^2/beta ~ 72 steps for kappa H = 6, beta = 0.05.
          if (kappa_h < 10.0)
            EXPECT_LT(last, 1e-9 * first) << "beta " << beta << " memory " << memory
                                          << " every " << every;
          else
            EXPECT_LT(last, first) << "beta " << beta << " memory " << memory;
        }
      }
    }
  }
}

}  // namespace
}  // namespace densus
