#include "engine/fluid_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/scene.hpp"
#include "engine/simd.hpp"
#include "engine/units.hpp"

namespace densus {

namespace {
/// Area of the disk (centre height yc, radius r) below height t.
double area_below(double t, double yc, double r) {
  const double z = std::clamp((t - yc) / r, -1.0, 1.0);
  return r * r * (z * std::sqrt(1.0 - z * z) + std::asin(z) + 0.5 * pi);
}
}  // namespace

FluidCoupling::FluidCoupling(const FluidParams& fluid, const DragParams& drag, const Scene& s,
                             int refresh_every)
    : drag_(drag),
      profile_(fluid, s.box.lx, s.walls.bottom.y, s.walls.top.y, s.walls.bottom.vx,
               s.walls.top.vx),
      lx_(s.box.lx),
      first_(s.particles.bulk_begin),
      last_(s.particles.bulk_end),
      refresh_every_(refresh_every > 0 ? refresh_every : default_refresh_every) {
  cache_profile();
  drag_.validate();
  if (refresh_every < 0) throw std::invalid_argument("FluidCoupling: refresh_every must be >= 0");
  refresh(s);
}

void FluidCoupling::sync_walls(const Scene& s) {
  const Walls& w = s.walls;
  profile_.set_walls(w.bottom.y, w.top.y, w.bottom.vx, w.top.vx);
  cache_profile();
  dilation_rate_ = follow_dilation_ ? w.top.vy / w.gap() : 0.0;
}

std::map<std::string, std::vector<double>> FluidCoupling::state() const {
  std::map<std::string, std::vector<double>> out;
  for (auto& [name, v] : profile_.state()) out["profile." + name] = v;
  out["phi"] = phi_;
  out["c"] = grain_.c;
  out["meta"] = {double(steps_since_refresh_), double(capped_)};
  // The rate of the last sync_walls, which saw the predicted top wall velocity: not what a
  // sync on the restored walls would give.
  out["dilation"] = {follow_dilation_ ? 1.0 : 0.0, dilation_rate_};
  std::vector<double>& deposits = out["deposits"];  // slab, then the sums, of every grain
  deposits.assign(deposits_.slab.begin(), deposits_.slab.end());
  for (const std::vector<double>* v : deposits_.sums())
    deposits.insert(deposits.end(), v->begin(), v->end());
  return out;
}

void FluidCoupling::restore(const std::map<std::string, std::vector<double>>& state,
                            const Scene& s) {
  std::map<std::string, std::vector<double>> profile;
  for (const auto& [name, v] : state)
    if (name.rfind("profile.", 0) == 0) profile[name.substr(8)] = v;
  profile_.restore(profile);
  const auto phi = state.find("phi"), c = state.find("c"), meta = state.find("meta");
  if (phi == state.end() || c == state.end() || meta == state.end() ||
      phi->second.size() != static_cast<std::size_t>(profile_.n_slabs()) ||
      c->second.size() != grain_.c.size() || meta->second.size() != 2)
    throw std::invalid_argument("FluidCoupling::restore: state of another cell or incomplete");
  phi_ = phi->second;
  grain_.c = c->second;
  steps_since_refresh_ = static_cast<int>(meta->second[0]);
  capped_ = static_cast<int>(meta->second[1]);
  h_ = -1.0;  // kick coefficients follow from the c_i at the next kick
  sync_walls(s);
  if (const auto d = state.find("dilation"); d != state.end() && d->second.size() == 2) {
    follow_dilation_ = d->second[0] != 0.0;
    dilation_rate_ = d->second[1];
  }
  const std::size_t n = grain_.c.size();
  deposits_.clear(n);
  if (const auto d = state.find("deposits"); d != state.end()) {
    if (d->second.size() != 8 * n)
      throw std::invalid_argument("FluidCoupling::restore: deposits of another cell");
    const double* q = d->second.data();
    for (std::size_t a = 0; a < n; ++a) deposits_.slab[a] = static_cast<int>(q[a]);
    for (std::vector<double>* v : deposits_.sums()) {
      q += n;
      v->assign(q, q + n);
    }
  }
  // Checkpoints written before the grains' sums held the last closing kick's deposits instead
  // (t, u, impulse of every grain): made here, as that version made them.
  if (const auto held = state.find("held"); held != state.end() && !held->second.empty()) {
    if (held->second.size() != 3 * n)
      throw std::invalid_argument("FluidCoupling::restore: held deposits of another cell");
    const double* h = held->second.data();
    for (std::size_t a = 0; a < n; ++a)
      profile_.deposit_at_height(h[a], h[2 * n + a] / s.dt, 0.5 * grain_.c[a], h[n + a]);
  }
}

void FluidCoupling::reset_to_couette() {
  deposits_.clear(grain_.c.size());
  profile_.reset_to_couette();
  cache_profile();
}

void FluidCoupling::cache_profile() {
  const int n = profile_.n_slabs();
  node_u_.resize(static_cast<std::size_t>(n) + 1);
  for (int j = 0; j <= n; ++j) node_u_[j] = profile_.node_velocity(j);
  y_bottom_ = profile_.node_y(0);
  slabs_per_height_ = n / profile_.gap();
}

void FluidCoupling::refresh(const Scene& s) {
  const Particles& p = s.particles;
  if (p.bulk_begin != first_ || p.bulk_end != last_)
    throw std::logic_error("FluidCoupling: the bulk grains changed after construction");
  const int n = profile_.n_slabs();
  // Solid area per slab, and with archimedes_sphere_volume the same weighted by 2 d_i/3 (the
  // spheres' volume in a layer of thickness d = 1, drag.hpp).
  const bool spheres = drag_.archimedes && drag_.archimedes_sphere_volume;
  std::vector<double> area(static_cast<std::size_t>(n), 0.0);
  std::vector<double> sphere(spheres ? static_cast<std::size_t>(n) : 0, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {  // bulk and wall grains: all of the solid
    const double y = p.y[i], r = p.radius[i], weight = 4.0 * r / 3.0;
    const int lo = profile_.slab_of(y - r), hi = profile_.slab_of(y + r);
    double below = area_below(profile_.node_y(lo), y, r);
    for (int j = lo; j <= hi; ++j) {
      const double next = area_below(profile_.node_y(j + 1), y, r);
      area[j] += next - below;
      if (spheres) sphere[j] += weight * (next - below);
      below = next;
    }
  }
  // Average over the band of about one mean diameter (d = 1) centred on each slab: 2k + 1
  // slabs, fewer at the walls; k = 0 for slabs of height >= d.
  const double dy = profile_.slab_width();
  const int k = std::max(0, static_cast<int>(std::lround(0.5 / dy - 0.5)));
  // phi of each slab from the solid per slab; returns how many slabs were capped.
  auto band_mean = [&](const std::vector<double>& solid, std::vector<double>& phi) {
    phi.assign(static_cast<std::size_t>(n), 0.0);
    int capped = 0;
    for (int j = 0; j < n; ++j) {
      const int lo = std::max(0, j - k), hi = std::min(n - 1, j + k);
      double sum = 0.0;
      for (int m = lo; m <= hi; ++m) sum += solid[m];
      double f = sum / (lx_ * dy * (hi - lo + 1));
      if (f > max_volume_fraction) {
        f = max_volume_fraction;
        ++capped;
      }
      phi[j] = f;
    }
    return capped;
  };
  std::vector<double> phi_sphere;
  if (spheres) band_mean(sphere, phi_sphere);
  capped_ = band_mean(area, phi_);  // capped_slabs() counts the area fraction's slabs
  const std::vector<double>& phi_factor = spheres ? phi_sphere : phi_;
  grain_.resize(last_ - first_);
  if (deposits_.slab.size() != last_ - first_) deposits_.clear(last_ - first_);
  for (std::size_t i = first_; i < last_; ++i)
    grain_.c[i - first_] =
        drag_coefficient(drag_, 2.0 * p.radius[i], phi_factor[profile_.slab_of(p.y[i])]);
  h_ = -1.0;  // kick coefficients are recomputed at the next kick
  steps_since_refresh_ = 0;
}

void FluidCoupling::deposit_grain(std::size_t a) {
  GrainDeposits& d = deposits_;
  if (d.slab[a] < 0) return;
  profile_.deposit_moments(d.slab[a], {d.force[a], d.force_frac[a], d.drag_u[a], d.drag_u_frac[a],
                                       d.drag[a], d.drag_frac[a], d.drag_frac2[a]});
  d.force[a] = d.force_frac[a] = d.drag_u[a] = d.drag_u_frac[a] = 0.0;
  d.drag[a] = d.drag_frac[a] = d.drag_frac2[a] = 0.0;
}

void FluidCoupling::GrainDeposits::clear(std::size_t n) {
  slab.assign(n, -1);
  for (std::vector<double>* v : sums()) v->assign(n, 0.0);
}

std::vector<std::vector<double>*> FluidCoupling::GrainDeposits::sums() {
  return {&force, &force_frac, &drag_u, &drag_u_frac, &drag, &drag_frac, &drag_frac2};
}

std::vector<const std::vector<double>*> FluidCoupling::GrainDeposits::sums() const {
  return {&force, &force_frac, &drag_u, &drag_u_frac, &drag, &drag_frac, &drag_frac2};
}

void FluidCoupling::GrainKicks::resize(std::size_t n) {
  for (auto* v : {&c, &k, &j_slip, &j_force, &d_slip, &d_cross, &d_force}) v->resize(n);
}

void FluidCoupling::KickRecord::resize(std::size_t n) {
  for (auto* v : {&t, &u, &impulse}) v->resize(n);
}

void FluidCoupling::set_half_step(const Scene& s, double h) {
  const Particles& p = s.particles;
  GrainKicks& g = grain_;
  for (std::size_t i = first_; i < last_; ++i) {
    const std::size_t a = i - first_;
    const double m = p.mass[i], c = g.c[a];
    // Same expression as exponential_kick(), so the velocity update is bit-identical to it.
    g.k[a] = h / m * relaxation_factor(c * h / m);
    // The ledger is linear in (slip, f) for J and quadratic for D: read its coefficients off
    // the tested kernel with unit inputs. Slip 1, f = 0: J = c h psi1, D = c h psi1(2x).
    double v = 0.0;
    const DragKick slip = exponential_kick_ledger(c, m, 1.0, 0.0, h, v);
    // Slip 0, f = 1: J = -c h^2 psi2/m, D = c h^3 C/m^2.
    v = 0.0;
    const DragKick force = exponential_kick_ledger(c, m, 0.0, 1.0, h, v);
    g.j_slip[a] = slip.impulse;
    g.j_force[a] = force.impulse;
    g.d_slip[a] = slip.dissipated;
    g.d_force[a] = force.dissipated;
    // Cross term of D: c h (slip)(-f h/m) psi1^2 = -slip f (c h psi1)(h psi1/m) (drag.cpp, B).
    g.d_cross[a] = slip.impulse * g.k[a];
  }
  h_ = h;
}

namespace {
/// The slab of the height t in slab units (t in [0, top + 1]): the top node's t is in the last.
[[gnu::always_inline]] inline int slab_at(double t, int top) {
  return std::min(static_cast<int>(t), top);
}

/// Where the grains of a kick feel the fluid: u_f(y) as FluidProfile::velocity (linear between
/// nodes, wall values outside the gap), from the height in slab units t (t in [0, n]; a NaN
/// height gives t = 0, as in slab_of(), so a diverged grain cannot index out of the profile).
struct ProfileAt {
  const double* node_u;
  double y_bottom, slabs_per_height, dilation_rate;
  int n;
  [[gnu::always_inline]] double t(double y) const {
    const double t = (y - y_bottom) * slabs_per_height, top = n;
    const double below = t < top ? t : top;  // std::min(t, top), as a select that vectorises
    return t >= 0.0 ? below : 0.0;
  }
  [[gnu::always_inline]] int slab(double t) const { return slab_at(t, n - 1); }
  [[gnu::always_inline]] double u(double t) const {
    const int k = slab(t);
    const double frac = t - k;
    return node_u[k] + frac * (node_u[k + 1] - node_u[k]);
  }
};

/// Per-grain kick coefficients (GrainKicks) as restrict pointers for the loops below.
struct Coefficients {
  const double *__restrict c, *__restrict k, *__restrict j_slip, *__restrict j_force,
      *__restrict d_slip, *__restrict d_cross, *__restrict d_force;
};

template <class GrainKicks>
Coefficients coefficients_of(const GrainKicks& g) {
  return {g.c.data(),      g.k.data(),       g.j_slip.data(), g.j_force.data(),
          g.d_slip.data(), g.d_cross.data(), g.d_force.data()};
}

/// What a recorded kick leaves of grain i: its impulse J_x and its dissipation D (x and y),
/// from the slips s and the other forces f (the ledger's coefficients, see set_half_step).
[[gnu::always_inline]] inline double kick_impulse(const Coefficients& g, std::size_t i,
                                                  double sx, double f_x) {
  return sx * g.j_slip[i] + f_x * g.j_force[i];
}
[[gnu::always_inline]] inline double kick_dissipation(const Coefficients& g, std::size_t i,
                                                      double sx, double sy, double f_x,
                                                      double f_y) {
  return sx * (sx * g.d_slip[i] - f_x * g.d_cross[i]) + f_x * f_x * g.d_force[i] +
         sy * (sy * g.d_slip[i] - f_y * g.d_cross[i]) + f_y * f_y * g.d_force[i];
}

/// The ledger's sums of a recorded kick over n grains: D, J_x and u J_x.
struct LedgerSums {
  double dissipated = 0.0, impulse = 0.0, work = 0.0;
};
/// In kLanes interleaved partial sums (grain a into lane a % kLanes), added in lane order at
/// the end: a sum in grain order is a chain of dependent additions (~4 cycles a grain), these
/// vectorise. The lanes are explicit, so every machine adds in the same order: the same bits
/// whatever its vector width. (The ledger only: nothing of the trajectory reads it.)
DENSUS_SIMD_CLONES LedgerSums ledger_sums(std::size_t n, const double* __restrict dissipated,
                                          const double* __restrict impulse,
                                          const double* __restrict u) {
  constexpr std::size_t kLanes = 8;
  double d[kLanes] = {}, j[kLanes] = {}, w[kLanes] = {};
  std::size_t a = 0;
  for (; a + kLanes <= n; a += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) {
      d[l] += dissipated[a + l];
      j[l] += impulse[a + l];
      w[l] += u[a + l] * impulse[a + l];
    }
  for (std::size_t l = 0; a < n; ++a, ++l) {
    d[l] += dissipated[a];
    j[l] += impulse[a];
    w[l] += u[a] * impulse[a];
  }
  LedgerSums sums;
  for (std::size_t l = 0; l < kLanes; ++l) {
    sums.dissipated += d[l];
    sums.impulse += j[l];
    sums.work += w[l];
  }
  return sums;
}

/// The grains' deposits (FluidCoupling::GrainDeposits) as restrict pointers for the loop below.
struct DepositSums {
  const int* __restrict slab;
  double *__restrict force, *__restrict force_frac, *__restrict drag_u, *__restrict drag_u_frac,
      *__restrict drag, *__restrict drag_frac, *__restrict drag_frac2;
};

/// One recorded kick into the deposits of grain i (FluidProfile::SlabMoments): force J/dt,
/// drag c/2 and u_seen at frac = t - d.slab[i]; with same_slab false it adds zero.
[[gnu::always_inline]] inline void add_kick_deposit(const DepositSums& d, std::size_t i,
                                                    bool same_slab, double t, double impulse,
                                                    double u, double c, double inv_dt) {
  const double f = same_slab ? impulse * inv_dt : 0.0, half_c = same_slab ? 0.5 * c : 0.0;
  const double frac = t - d.slab[i], cu = half_c * u;
  d.force[i] += f;
  d.force_frac[i] += f * frac;
  d.drag_u[i] += cu;
  d.drag_u_frac[i] += cu * frac;
  d.drag[i] += half_c;
  d.drag_frac[i] += half_c * frac;
  d.drag_frac2[i] += half_c * frac * frac;
}

/// The kick into the deposits of every grain still in the slab of its sums (slab_at);
/// returns how many are not, which add nothing here.
DENSUS_SIMD_CLONES std::size_t add_kick_deposits(std::size_t n, int top, const DepositSums d,
                                                 const double* __restrict t,
                                                 const double* __restrict impulse,
                                                 const double* __restrict u,
                                                 const double* __restrict c, double inv_dt) {
  std::size_t moved = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool same = slab_at(t[i], top) == d.slab[i];
    moved += same ? 0 : 1;
    add_kick_deposit(d, i, same, t[i], impulse[i], u[i], c[i], inv_dt);
  }
  return moved;
}

/// Steps 1-4 for n grains, arrays from the first bulk grain (FluidCoupling::open_step): each
/// line is the arithmetic of the separate loops it replaces (the recorded kick, the drift of x
/// folded into [0, lx) and of y, the copy, the predictor kick), so the bits are theirs; one
/// pass instead of six, and vectorised (engine/simd.hpp). `before` is the profile of the
/// opening kick, `after` the one synced to the moved walls.
DENSUS_SIMD_CLONES void open_kicks(
    std::size_t n, const ProfileAt before, const ProfileAt after, double dt, double lx,
    const Coefficients g, double* __restrict x, double* __restrict y, double* __restrict vx,
    double* __restrict vy, double* __restrict saved_x, double* __restrict saved_y,
    double* __restrict fx, double* __restrict fy, double* __restrict t_out,
    double* __restrict u_out, double* __restrict impulse_out,
    double* __restrict dissipated_out) {
  for (std::size_t i = 0; i < n; ++i) {
    const double f_x = fx[i], f_y = fy[i], c = g.c[i], k = g.k[i];
    // Opening kick. Slip; the fluid has u_y = 0 (or the affine dilation, set_follow_dilation).
    const double t = before.t(y[i]);
    const double u = before.u(t);
    const double sx = u - vx[i], sy = before.dilation_rate * (y[i] - before.y_bottom) - vy[i];
    t_out[i] = t;  // the record of the kick
    u_out[i] = u;
    impulse_out[i] = kick_impulse(g, i, sx, f_x);
    dissipated_out[i] = kick_dissipation(g, i, sx, sy, f_x, f_y);
    const double wx = vx[i] + (f_x + c * sx) * k;
    const double wy = vy[i] + (f_y + c * sy) * k;
    // Drift, x folded into [0, lx) as Box::fold_x.
    const double xn = x[i] + wx * dt;
    double shift = 0.0;
    if (xn >= lx) shift = lx;
    if (xn < 0.0) shift = -lx;
    x[i] = xn - shift;
    const double yn = y[i] + wy * dt;
    y[i] = yn;
    saved_x[i] = wx;
    saved_y[i] = wy;
    // Predictor kick at the new height, same F(t).
    const double t1 = after.t(yn);
    const double u1 = after.u(t1);
    const double px = u1 - wx, py = after.dilation_rate * (yn - after.y_bottom) - wy;
    vx[i] = wx + (f_x + c * px) * k;
    vy[i] = wy + (f_y + c * py) * k;
    fx[i] = 0.0;
    fy[i] = 0.0;
  }
}

/// Step 7 for n grains: v = saved, then the recorded closing kick (the restore is fused in, as
/// in the dry step's kick_from).
DENSUS_SIMD_CLONES void close_kick(std::size_t n, const ProfileAt at, const Coefficients g,
                                   const double* __restrict y, double* __restrict vx,
                                   double* __restrict vy, const double* __restrict saved_x,
                                   const double* __restrict saved_y,
                                   const double* __restrict fx, const double* __restrict fy,
                                   double* __restrict t_out, double* __restrict u_out,
                                   double* __restrict impulse_out,
                                   double* __restrict dissipated_out) {
  for (std::size_t i = 0; i < n; ++i) {
    const double t = at.t(y[i]);
    const double u = at.u(t);
    const double wx = saved_x[i], wy = saved_y[i], f_x = fx[i], f_y = fy[i];
    const double sx = u - wx, sy = at.dilation_rate * (y[i] - at.y_bottom) - wy;
    t_out[i] = t;  // the record of the kick
    u_out[i] = u;
    impulse_out[i] = kick_impulse(g, i, sx, f_x);
    dissipated_out[i] = kick_dissipation(g, i, sx, sy, f_x, f_y);
    vx[i] = wx + (f_x + g.c[i] * sx) * g.k[i];
    vy[i] = wy + (f_y + g.c[i] * sy) * g.k[i];
  }
}
}  // namespace

void FluidCoupling::open_step(Scene& s, HalfStep& half) {
  const double h = 0.5 * s.dt;
  if (h != h_) set_half_step(s, h);
  const ProfileAt before{node_u_.data(), y_bottom_, slabs_per_height_, dilation_rate_,
                         profile_.n_slabs()};
  node_u_before_.swap(node_u_);  // `before` keeps pointing at these values
  sync_walls(s);
  const ProfileAt after{node_u_.data(), y_bottom_, slabs_per_height_, dilation_rate_,
                        profile_.n_slabs()};
  Particles& p = s.particles;
  Forces& f = s.forces;
  const std::size_t n = last_ - first_, b = first_;
  half.vx.resize(n);
  half.vy.resize(n);
  record_.resize(n);
  dissipated_.resize(n);
  open_kicks(n, before, after, s.dt, s.box.lx, coefficients_of(grain_), p.x.data() + b,
             p.y.data() + b, p.vx.data() + b, p.vy.data() + b, half.vx.data(), half.vy.data(),
             f.fx.data() + b, f.fy.data() + b, record_.t.data(), record_.u.data(),
             record_.impulse.data(), dissipated_.data());
  record_kick(s);
}

void FluidCoupling::close_step(Scene& s, const HalfStep& half) {
  const double h = 0.5 * s.dt;
  if (h != h_) set_half_step(s, h);
  const ProfileAt at{node_u_.data(), y_bottom_, slabs_per_height_, dilation_rate_,
                     profile_.n_slabs()};
  Particles& p = s.particles;
  const Forces& f = s.forces;
  const std::size_t n = last_ - first_, b = first_;
  record_.resize(n);
  dissipated_.resize(n);
  close_kick(n, at, coefficients_of(grain_), p.y.data() + b, p.vx.data() + b, p.vy.data() + b,
             half.vx.data(), half.vy.data(), f.fx.data() + b, f.fy.data() + b,
             record_.t.data(), record_.u.data(), record_.impulse.data(), dissipated_.data());
  record_kick(s);
}

void FluidCoupling::record_kick(const Scene& s) {
  const KickRecord& r = record_;
  GrainDeposits& d = deposits_;
  const std::size_t n = r.t.size();
  const LedgerSums sums = ledger_sums(n, dissipated_.data(), r.impulse.data(), r.u.data());
  sum_dissipated_ += sums.dissipated;
  sum_work_ += sums.work;
  sum_impulse_ += sums.impulse;
  // The step's mean force J/dt at the grain's height, with its share of d(J/dt)/du: two
  // recorded half kicks per step, each c h/dt = c/2 for the slow response (see the header).
  const int top = profile_.n_slabs() - 1;
  const double inv_dt = 1.0 / s.dt;
  const DepositSums sums_of{d.slab.data(),   d.force.data(),       d.force_frac.data(),
                            d.drag_u.data(), d.drag_u_frac.data(), d.drag.data(),
                            d.drag_frac.data(), d.drag_frac2.data()};
  if (add_kick_deposits(n, top, sums_of, r.t.data(), r.impulse.data(), r.u.data(),
                        grain_.c.data(), inv_dt) == 0)
    return;
  // Grains that changed slab (rare: a slab is d/3 high): their sums go into the profile, and
  // this kick starts new ones.
  for (std::size_t a = 0; a < n; ++a)
    if (const int k = slab_at(r.t[a], top); k != d.slab[a]) {
      deposit_grain(a);
      d.slab[a] = k;
      add_kick_deposit(sums_of, a, true, r.t[a], r.impulse[a], r.u[a], grain_.c[a], inv_dt);
    }
}

void FluidCoupling::end_step(const Scene& s) {
  drag_power_ = sum_dissipated_ / s.dt;
  to_grain_power_ = sum_work_ / s.dt;
  step_impulse_x_ = sum_impulse_;
  sum_dissipated_ = sum_work_ = sum_impulse_ = 0.0;
  const bool refresh_due = ++steps_since_refresh_ >= refresh_every_;
  if (profile_.solves_at_end_step())
    for (std::size_t a = 0; a < deposits_.slab.size(); ++a) deposit_grain(a);
  if (profile_.end_step()) cache_profile();
  if (refresh_due) refresh(s);
}

double FluidCoupling::wall_power(const Scene& s) const {
  const Walls& w = s.walls;
  return lx_ * (profile_.wall_shear_stress_top() * w.top.vx -
                profile_.wall_shear_stress_bottom() * w.bottom.vx);
}

double FluidCoupling::profile_gain() const {
  double sum_c = 0.0;
  for (double c : grain_.c) sum_c += c;
  const double h = profile_.gap();
  return sum_c / (profile_.viscosity() * lx_ * h) * (h / pi) * (h / pi);
}

std::unique_ptr<FluidCoupling> make_fluid_coupling(const FluidParams& fluid,
                                                   const DragParams& drag, const Scene& s,
                                                   int refresh_every) {
  drag.validate();
  if (drag.viscosity == 0.0 && fluid.viscosity == 0.0) return nullptr;  // dry
  return std::make_unique<FluidCoupling>(fluid, drag, s, refresh_every);
}

}  // namespace densus
