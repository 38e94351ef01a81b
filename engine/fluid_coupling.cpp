#include "engine/fluid_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/scene.hpp"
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
  if (drag_.viscosity != fluid.viscosity)
    throw std::invalid_argument("FluidCoupling: DragParams.viscosity " +
                                std::to_string(drag_.viscosity) + " differs from " +
                                "FluidParams.viscosity " + std::to_string(fluid.viscosity));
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
  std::vector<double> c;
  for (const GrainKick& g : grain_) c.push_back(g.c);
  out["c"] = std::move(c);
  out["meta"] = {double(steps_since_refresh_), double(capped_)};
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
      c->second.size() != grain_.size() || meta->second.size() != 2)
    throw std::invalid_argument("FluidCoupling::restore: state of another cell or incomplete");
  phi_ = phi->second;
  for (std::size_t k = 0; k < grain_.size(); ++k) grain_[k].c = c->second[k];
  steps_since_refresh_ = static_cast<int>(meta->second[0]);
  capped_ = static_cast<int>(meta->second[1]);
  h_ = -1.0;  // kick coefficients follow from the c_i at the next kick
  sync_walls(s);
}

void FluidCoupling::reset_to_couette() {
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
  phi_.assign(static_cast<std::size_t>(n), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {  // bulk and wall grains: all of the solid
    const double y = p.y[i], r = p.radius[i];
    const int lo = profile_.slab_of(y - r), hi = profile_.slab_of(y + r);
    double below = area_below(profile_.node_y(lo), y, r);
    for (int j = lo; j <= hi; ++j) {
      const double next = area_below(profile_.node_y(j + 1), y, r);
      phi_[j] += next - below;
      below = next;
    }
  }
  // Average over the band of about one mean diameter (d = 1) centred on each slab: 2k + 1
  // slabs, fewer at the walls; k = 0 for slabs of height >= d.
  const double dy = profile_.slab_width();
  const int k = std::max(0, static_cast<int>(std::lround(0.5 / dy - 0.5)));
  const std::vector<double> area = phi_;
  capped_ = 0;
  for (int j = 0; j < n; ++j) {
    const int lo = std::max(0, j - k), hi = std::min(n - 1, j + k);
    double sum = 0.0;
    for (int m = lo; m <= hi; ++m) sum += area[m];
    double f = sum / (lx_ * dy * (hi - lo + 1));
    if (f > max_volume_fraction) {
      f = max_volume_fraction;
      ++capped_;
    }
    phi_[j] = f;
  }
  grain_.resize(last_ - first_);
  for (std::size_t i = first_; i < last_; ++i)
    grain_[i - first_].c =
        drag_coefficient(drag_, 2.0 * p.radius[i], phi_[profile_.slab_of(p.y[i])]);
  h_ = -1.0;  // kick coefficients are recomputed at the next kick
  steps_since_refresh_ = 0;
}

void FluidCoupling::set_half_step(const Scene& s, double h) {
  const Particles& p = s.particles;
  for (std::size_t i = first_; i < last_; ++i) {
    GrainKick& g = grain_[i - first_];
    const double m = p.mass[i];
    // Same expression as exponential_kick(), so the velocity update is bit-identical to it.
    g.k = h / m * relaxation_factor(g.c * h / m);
    // The ledger is linear in (slip, f) for J and quadratic for D: read its coefficients off
    // the tested kernel with unit inputs. Slip 1, f = 0: J = c h psi1, D = c h psi1(2x).
    double v = 0.0;
    const DragKick slip = exponential_kick_ledger(g.c, m, 1.0, 0.0, h, v);
    // Slip 0, f = 1: J = -c h^2 psi2/m, D = c h^3 C/m^2.
    v = 0.0;
    const DragKick force = exponential_kick_ledger(g.c, m, 0.0, 1.0, h, v);
    g.j_slip = slip.impulse;
    g.j_force = force.impulse;
    g.d_slip = slip.dissipated;
    g.d_force = force.dissipated;
    // Cross term of D: c h (slip)(-f h/m) psi1^2 = -slip f (c h psi1)(h psi1/m) (drag.cpp, B).
    g.d_cross = slip.impulse * g.k;
  }
  h_ = h;
}

template <bool Record>
void FluidCoupling::kick_grains(Scene& s) {
  Particles& p = s.particles;
  const Forces& f = s.forces;
  const double inv_dt = 1.0 / s.dt;
  const int n = profile_.n_slabs();
  double dissipated = 0.0, work = 0.0, impulse = 0.0;
  for (std::size_t i = first_; i < last_; ++i) {
    const GrainKick& g = grain_[i - first_];
    // u_f(y_i) as FluidProfile::velocity (linear between nodes, wall values outside the gap),
    // and the slab of y_i as FluidProfile::slab_of, from one position in slab units.
    // (A NaN height goes to slab 0, as in slab_of(), so a diverged grain cannot index out of
    // the profile.)
    double t = (p.y[i] - y_bottom_) * slabs_per_height_;
    t = t >= 0.0 ? std::min(t, double(n)) : 0.0;
    const int slab = std::min(static_cast<int>(t), n - 1);
    const double frac = t - slab;
    const double u = node_u_[slab] + frac * (node_u_[slab + 1] - node_u_[slab]);
    // Slip; the fluid has u_y = 0 (or the affine dilation, see set_follow_dilation).
    const double sx = u - p.vx[i], sy = dilation_rate_ * (p.y[i] - y_bottom_) - p.vy[i];
    const double fx = f.fx[i], fy = f.fy[i];
    if constexpr (Record) {
      const double jx = sx * g.j_slip + fx * g.j_force;
      dissipated += sx * (sx * g.d_slip - fx * g.d_cross) + fx * fx * g.d_force +
                    sy * (sy * g.d_slip - fy * g.d_cross) + fy * fy * g.d_force;
      impulse += jx;
      work += u * jx;
      // The step's mean force J/dt at the grain's height, with its share of d(J/dt)/du: two
      // recorded half kicks per step, each c h/dt = c/2 for the slow response (see the header).
      profile_.deposit_at(slab, frac, jx * inv_dt, 0.5 * g.c, u);
    }
    p.vx[i] += (fx + g.c * sx) * g.k;
    p.vy[i] += (fy + g.c * sy) * g.k;
  }
  if constexpr (Record) {
    sum_dissipated_ += dissipated;
    sum_work_ += work;
    sum_impulse_ += impulse;
  }
}

void FluidCoupling::kick(Scene& s, double h, bool record) {
  if (h != h_) set_half_step(s, h);
  if (record)
    kick_grains<true>(s);
  else
    kick_grains<false>(s);
}

void FluidCoupling::end_step(const Scene& s) {
  drag_power_ = sum_dissipated_ / s.dt;
  to_grain_power_ = sum_work_ / s.dt;
  step_impulse_x_ = sum_impulse_;
  sum_dissipated_ = sum_work_ = sum_impulse_ = 0.0;
  if (profile_.end_step()) cache_profile();
  if (++steps_since_refresh_ >= refresh_every_) refresh(s);
}

double FluidCoupling::wall_power(const Scene& s) const {
  const Walls& w = s.walls;
  return lx_ * (profile_.wall_shear_stress_top() * w.top.vx -
                profile_.wall_shear_stress_bottom() * w.bottom.vx);
}

double FluidCoupling::profile_gain() const {
  double sum_c = 0.0;
  for (const GrainKick& g : grain_) sum_c += g.c;
  const double h = profile_.gap();
  return sum_c / (drag_.viscosity * lx_ * h) * (h / pi) * (h / pi);
}

std::unique_ptr<FluidCoupling> make_fluid_coupling(const FluidParams& fluid,
                                                   const DragParams& drag, const Scene& s,
                                                   int refresh_every) {
  drag.validate();
  if (drag.viscosity == 0.0 && fluid.viscosity == 0.0) return nullptr;  // dry
  return std::make_unique<FluidCoupling>(fluid, drag, s, refresh_every);
}

}  // namespace densus
