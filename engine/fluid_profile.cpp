#include "engine/fluid_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace densus {

void FluidParams::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("FluidParams: " + what); };
  if (!(viscosity > 0.0) || !std::isfinite(viscosity)) fail("viscosity must be finite and > 0");
  if (scheme != ProfileScheme::semi_implicit && scheme != ProfileScheme::explicit_paper)
    fail("scheme must be semi_implicit or explicit_paper");
  if (profile_every < 1) fail("profile_every must be >= 1");
  if (profile_memory < 1) fail("profile_memory must be >= 1");
  if (n_slabs < 0) fail("n_slabs must be >= 0 (0: from slab_height)");
  if (!(slab_height > 0.0) || !std::isfinite(slab_height))
    fail("slab_height must be finite and > 0");
  if (!(central_band > 0.0 && central_band <= 1.0)) fail("central_band must be in (0, 1]");
}

int FluidParams::slabs_for(double gap) const {
  if (n_slabs > 0) return n_slabs;
  if (!(gap > 0.0) || !std::isfinite(gap))
    throw std::invalid_argument("FluidParams::slabs_for: the gap must be finite and > 0");
  return static_cast<int>(std::max(4.0, std::round(gap / slab_height)));
}

FluidParams FluidParams::paper(double viscosity, int n_slabs) {
  FluidParams p;
  p.viscosity = viscosity;
  p.scheme = ProfileScheme::explicit_paper;
  p.profile_every = 200;
  p.profile_memory = 10000;
  p.n_slabs = n_slabs;
  return p;
}

FluidProfile::FluidProfile(const FluidParams& params, double lx, double y_bottom, double y_top,
                           double v_bottom, double v_top)
    : scheme_(params.scheme),
      viscosity_(params.viscosity),
      every_(params.profile_every),
      memory_(params.profile_memory),
      n_slabs_(0),
      central_band_(params.central_band),
      lx_(lx) {
  params.validate();
  if (!(lx > 0.0)) throw std::invalid_argument("FluidProfile: lx must be > 0");
  set_walls(y_bottom, y_top, v_bottom, v_top);
  n_slabs_ = params.slabs_for(y_top - y_bottom);
  const std::size_t record = static_cast<std::size_t>(n_slabs_) + 1;
  ring_.assign(record * static_cast<std::size_t>(memory_), 0.0);
  ring_sum_.assign(record, 0.0);
  mean_dev_.assign(record, 0.0);
  sums_.assign(record, NodeSums{});
  sol_.assign(record, 0.0);
  diag_.assign(record, 0.0);
  rhs_.assign(record, 0.0);
  fresh_.assign(record, 0.0);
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

void FluidProfile::deposit(double y, double fx_coupling) {
  double t = (y - y_bottom_) / gap() * n_slabs_;
  if (!(t >= 0.0)) t = 0.0;  // also catches NaN
  deposit_at_height(std::min(t, static_cast<double>(n_slabs_)), fx_coupling, 0.0, 0.0);
}

bool FluidProfile::end_step() {
  if (++pending_steps_ < every_) return false;
  solve_and_push();
  return true;
}

std::map<std::string, std::vector<double>> FluidProfile::state() const {
  std::vector<double> sums;
  for (const NodeSums& a : sums_) sums.insert(sums.end(), {a.force, a.drag_u, a.drag, a.drag_next});
  return {{"meta",
           {double(n_slabs_), double(pending_steps_), double(solves_), double(ring_next_),
            last_total_load_, mean_tau_bottom_, mean_tau_top_}},
          {"sums", sums},
          {"ring", ring_},
          {"ring_sum", ring_sum_},
          {"mean_dev", mean_dev_}};
}

void FluidProfile::restore(const std::map<std::string, std::vector<double>>& state) {
  auto field = [&](const char* name, std::size_t size) -> const std::vector<double>& {
    const auto it = state.find(name);
    if (it == state.end() || (size > 0 && it->second.size() != size))
      throw std::invalid_argument(std::string("FluidProfile::restore: field '") + name +
                                  "' missing or of the wrong size");
    return it->second;
  };
  const std::vector<double>& meta = field("meta", 7);
  n_slabs_ = static_cast<int>(meta[0]);
  pending_steps_ = static_cast<int>(meta[1]);
  solves_ = static_cast<long>(meta[2]);
  ring_next_ = static_cast<int>(meta[3]);
  last_total_load_ = meta[4];
  mean_tau_bottom_ = meta[5];
  mean_tau_top_ = meta[6];
  const std::size_t record = static_cast<std::size_t>(n_slabs_) + 1;
  ring_ = field("ring", record * static_cast<std::size_t>(memory_));
  ring_sum_ = field("ring_sum", record);
  mean_dev_ = field("mean_dev", record);
  const std::vector<double>& sums = field("sums", 4 * record);
  sums_.resize(record);
  for (std::size_t k = 0; k < record; ++k)
    sums_[k] = {sums[4 * k], sums[4 * k + 1], sums[4 * k + 2], sums[4 * k + 3]};
  for (auto* v : {&sol_, &diag_, &rhs_, &fresh_}) v->assign(record, 0.0);
}

void FluidProfile::reset_to_couette() {
  std::fill(ring_.begin(), ring_.end(), 0.0);
  std::fill(ring_sum_.begin(), ring_sum_.end(), 0.0);
  std::fill(mean_dev_.begin(), mean_dev_.end(), 0.0);
  std::fill(sums_.begin(), sums_.end(), NodeSums{});
  mean_tau_bottom_ = mean_tau_top_ = 0.0;
  ring_next_ = 0;
  pending_steps_ = 0;
}

void FluidProfile::solve_and_push() {
  const int n = n_slabs_;
  const double e = viscosity_ / slab_width();  // eta_f/dy
  // Loads per unit length along x and per step: SM Eq. 4 with dV = lx dy, averaged over the
  // pending steps. explicit_paper keeps only the forces (no drag matrix, no linearisation).
  const double per = 1.0 / (lx_ * pending_steps_);
  const bool newton = scheme_ == ProfileScheme::semi_implicit;
  for (NodeSums& a : sums_) {
    a.force *= per;
    a.drag_u = newton ? a.drag_u * per : 0.0;
    a.drag = newton ? a.drag * per : 0.0;
    a.drag_next = newton ? a.drag_next * per : 0.0;
  }
  // Couette nodal values, then the deviation w = u - Couette (w_0 = w_n = 0) from
  //   e (w_{k-1} - 2 w_k + w_{k+1}) - (C w)_k = P_k - B_k + (C couette)_k,   k = 1 .. n-1,
  // written with the symmetric positive definite matrix e (-D2) + C and solved by Thomas, with
  // off-diagonals o_k = C_k,k+1 - e between nodes k and k + 1.
  std::vector<double>& u = sol_;
  for (int k = 0; k <= n; ++k) u[k] = v_bottom_ + (v_top_ - v_bottom_) * k / n;
  auto c_times = [&](int k) {  // (C u)_k with the current u on nodes 0..n
    double r = sums_[k].drag * u[k];
    if (k > 0) r += sums_[k - 1].drag_next * u[k - 1];
    if (k < n) r += sums_[k].drag_next * u[k + 1];
    return r;
  };
  for (int k = 1; k < n; ++k) {
    diag_[k] = 2.0 * e + sums_[k].drag;
    rhs_[k] = -(sums_[k].force - sums_[k].drag_u + c_times(k));
  }
  for (int k = 2; k < n; ++k) {
    const double o = sums_[k - 1].drag_next - e;
    const double m = o / diag_[k - 1];
    diag_[k] -= m * o;
    rhs_[k] -= m * rhs_[k - 1];
  }
  std::vector<double>& w = fresh_;  // deviations at the nodes, reused below as the record
  w[0] = 0.0;
  w[n] = 0.0;
  for (int k = n - 1; k >= 1; --k)
    w[k] = (rhs_[k] - (sums_[k].drag_next - e) * w[k + 1]) / diag_[k];
  for (int k = 1; k < n; ++k) u[k] += w[k];
  // Loads at the solution, Q_k = P_k - B_k + (C u)_k, and the wall stresses minus Couette's:
  // tau_b = e (u_1 - u_0) - Q_0, tau_t = e (u_n - u_{n-1}) + Q_n.
  auto load = [&](int k) { return sums_[k].force - sums_[k].drag_u + c_times(k); };
  double total = 0.0;
  for (int k = 0; k <= n; ++k) total += load(k);
  const double tau_b = e * w[1] - load(0), tau_t = -e * w[n - 1] + load(n);
  last_total_load_ = total;
  // Record layout [w_1 .. w_{n-1}, tau_b', tau_t'] (in place: w_k moves to slot k - 1).
  for (int k = 1; k < n; ++k) w[k - 1] = w[k];
  w[n - 1] = tau_b;
  w[n] = tau_t;

  // The new record replaces the oldest one (the ring starts full of zero records: Couette).
  double* rec = ring_.data() + static_cast<std::size_t>(ring_next_) * (n + 1);
  for (int k = 0; k <= n; ++k) {
    ring_sum_[k] += w[k] - rec[k];
    rec[k] = w[k];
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
  std::fill(sums_.begin(), sums_.end(), NodeSums{});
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
