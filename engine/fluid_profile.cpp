#include "engine/fluid_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace densus {

void FluidParams::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("FluidParams: " + what); };
  if (!(viscosity > 0.0) || !std::isfinite(viscosity)) fail("viscosity must be finite and > 0");
  if (profile_every < 1) fail("profile_every must be >= 1");
  if (profile_memory < 1) fail("profile_memory must be >= 1");
  if (n_slabs < 1) fail("n_slabs must be >= 1");
  if (!(central_band > 0.0 && central_band <= 1.0)) fail("central_band must be in (0, 1]");
}

FluidProfile::FluidProfile(const FluidParams& params, double lx, double y_bottom, double y_top,
                           double v_bottom, double v_top)
    : viscosity_(params.viscosity),
      every_(params.profile_every),
      memory_(params.profile_memory),
      n_slabs_(params.n_slabs),
      central_band_(params.central_band),
      lx_(lx) {
  params.validate();
  if (!(lx > 0.0)) throw std::invalid_argument("FluidProfile: lx must be > 0");
  set_walls(y_bottom, y_top, v_bottom, v_top);
  const std::size_t record = static_cast<std::size_t>(n_slabs_) + 1;
  ring_.assign(record * static_cast<std::size_t>(memory_), 0.0);
  ring_sum_.assign(record, 0.0);
  mean_dev_.assign(record, 0.0);
  slab_force_.assign(static_cast<std::size_t>(n_slabs_), 0.0);
}

void FluidProfile::set_walls(double y_bottom, double y_top, double v_bottom, double v_top) {
  if (!(y_top > y_bottom)) throw std::invalid_argument("FluidProfile: needs y_top > y_bottom");
  y_bottom_ = y_bottom;
  y_top_ = y_top;
  v_bottom_ = v_bottom;
  v_top_ = v_top;
}

int FluidProfile::slab_of(double y) const {
  const double s = (y - y_bottom_) / gap();
  const double t = std::floor(s * n_slabs_);
  if (!(t >= 0.0)) return 0;  // also catches NaN
  return t >= n_slabs_ ? n_slabs_ - 1 : static_cast<int>(t);
}

bool FluidProfile::end_step() {
  if (++pending_steps_ < every_) return false;
  solve_and_push();
  return true;
}

void FluidProfile::reset_to_couette() {
  std::fill(ring_.begin(), ring_.end(), 0.0);
  std::fill(ring_sum_.begin(), ring_sum_.end(), 0.0);
  std::fill(mean_dev_.begin(), mean_dev_.end(), 0.0);
  std::fill(slab_force_.begin(), slab_force_.end(), 0.0);
  mean_tau_bottom_ = mean_tau_top_ = 0.0;
  ring_next_ = 0;
  pending_steps_ = 0;
}

void FluidProfile::solve_and_push() {
  const int n = n_slabs_;
  const double dy = slab_width();
  // G_j = int_0^{y_j} <F_x> dy at the nodes: the slab impulse per unit length along x is
  // (sum of grain forces)/(lx x steps), whatever the slab height (SM Eq. 4 with dV = lx dy).
  const double per_length = 1.0 / (lx_ * pending_steps_);
  std::vector<double> g(static_cast<std::size_t>(n) + 1, 0.0);
  for (int j = 0; j < n; ++j) g[j + 1] = g[j] + slab_force_[j] * per_length;
  // Trapezoid of G per slab, exact for piecewise-constant forcing. The deviation from Couette
  // uses G - mean(G), so w vanishes at both walls: tau_0 = eta (V_t - V_b)/H - mean(G).
  double g_mean = 0.0;
  for (int j = 0; j < n; ++j) g_mean += 0.5 * (g[j] + g[j + 1]);
  g_mean /= n;

  std::vector<double> fresh(static_cast<std::size_t>(n) + 1);
  double w = 0.0;
  for (int j = 1; j < n; ++j) {
    w += dy / viscosity_ * (0.5 * (g[j - 1] + g[j]) - g_mean);
    fresh[j - 1] = w;
  }
  fresh[n - 1] = -g_mean;    // tau_bottom minus the Couette stress
  fresh[n] = g[n] - g_mean;  // tau_top minus the Couette stress

  // The new record replaces the oldest one (the ring starts full of zero records: Couette).
  double* rec = ring_.data() + static_cast<std::size_t>(ring_next_) * (n + 1);
  for (int k = 0; k <= n; ++k) {
    ring_sum_[k] += fresh[k] - rec[k];
    rec[k] = fresh[k];
  }
  if (++ring_next_ == memory_) {  // once per wrap, re-add from scratch so rounding cannot drift
    ring_next_ = 0;
    std::fill(ring_sum_.begin(), ring_sum_.end(), 0.0);
    for (std::size_t i = 0; i < ring_.size(); ++i) ring_sum_[i % (n + 1)] += ring_[i];
  }
  const double inv_m = 1.0 / memory_;
  for (int j = 1; j < n; ++j) mean_dev_[j] = ring_sum_[j - 1] * inv_m;
  mean_tau_bottom_ = ring_sum_[n - 1] * inv_m;
  mean_tau_top_ = ring_sum_[n] * inv_m;
  ++solves_;
  std::fill(slab_force_.begin(), slab_force_.end(), 0.0);
  pending_steps_ = 0;
}

double FluidProfile::velocity(double y) const {
  const double s = std::clamp((y - y_bottom_) / gap(), 0.0, 1.0);
  const double t = s * n_slabs_;
  const int j = std::min(static_cast<int>(t), n_slabs_ - 1);
  const double f = t - j;
  const double w = mean_dev_[j] + f * (mean_dev_[j + 1] - mean_dev_[j]);
  return v_bottom_ + (v_top_ - v_bottom_) * s + w;
}

double FluidProfile::shear_rate(double y) const {
  const int j = slab_of(y);
  return (v_top_ - v_bottom_) / gap() + (mean_dev_[j + 1] - mean_dev_[j]) / slab_width();
}

double FluidProfile::mean_fluid_shear_stress() const {
  const double half = 0.5 * central_band_ * gap();
  const double mid = 0.5 * (y_bottom_ + y_top_);
  return viscosity_ * (velocity(mid + half) - velocity(mid - half)) / (2.0 * half);
}

double FluidProfile::wall_shear_stress_bottom() const {
  return viscosity_ * (v_top_ - v_bottom_) / gap() + mean_tau_bottom_;
}

double FluidProfile::wall_shear_stress_top() const {
  return viscosity_ * (v_top_ - v_bottom_) / gap() + mean_tau_top_;
}

double FluidProfile::dissipated_power() const {
  const double dy = slab_width();
  const double couette = (v_top_ - v_bottom_) / gap();
  double sum = 0.0;
  for (int j = 0; j < n_slabs_; ++j) {
    const double rate = couette + (mean_dev_[j + 1] - mean_dev_[j]) / dy;
    sum += rate * rate;
  }
  return viscosity_ * sum * dy;
}

}  // namespace densus
