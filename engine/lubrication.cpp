#include "engine/lubrication.hpp"

#include <cmath>
#include <stdexcept>

#include "engine/scene.hpp"
#include "engine/units.hpp"

namespace densus {

void LubricationParams::validate() const {
  if (!(viscosity >= 0.0)) throw std::invalid_argument("lubrication: viscosity must be >= 0");
  if (!(delta > 0.0)) throw std::invalid_argument("lubrication: delta must be > 0");
}

FilmCoefficients film_coefficients(const LubricationParams& p, double ri, double rj, double gap) {
  if (gap >= 0.5 * (ri + rj)) return {0.0, 0.0};  // h > (d_i + d_j)/4: truncated
  const double dij = 4.0 * ri * rj / (ri + rj);   // 2 d_i d_j / (d_i + d_j)
  const double film = std::max(gap, 0.0) + p.delta;
  const double an = 0.375 * pi * p.viscosity * dij / film;
  const double at = 0.5 * pi * p.viscosity * std::max(0.0, std::log(dij / (2.0 * film)));
  return {an, at};
}

Lubrication::Lubrication(const LubricationParams& params, double d_max, double skin)
    : params_(params), list_(skin, 0.5 * d_max) {  // range: the largest cutoff (d_i+d_j)/4
  params_.validate();
}

double Lubrication::sweep(Scene& s, double h, bool forward) {
  Particles& p = s.particles;
  const std::size_t n = list_.size();
  double dissipated = 0.0;
  std::size_t active = 0;
  const double top_inv_mass = s.walls.top.mass > 0.0 ? 1.0 / s.walls.top.mass : 0.0;
  for (std::size_t q = 0; q < n; ++q) {
    const std::size_t k = forward ? q : n - 1 - q;
    const std::uint32_t i = list_.first[k], j = list_.second[k];
    const double dx = s.box.wrap_dx(p.x[i] - p.x[j]), dy = p.y[i] - p.y[j];
    const double dist = std::sqrt(dx * dx + dy * dy);
    const FilmCoefficients a = film_coefficients(params_, p.radius[i], p.radius[j],
                                                 dist - p.radius[i] - p.radius[j]);
    if (a.normal == 0.0) continue;
    ++active;
    const double nx = dx / dist, ny = dy / dist, tx = -ny, ty = nx;
    const bool bi = p.kind[i] == Kind::bulk, bj = p.kind[j] == Kind::bulk;
    const double wi = bi ? p.inv_mass[i] : 0.0, wj = bj ? p.inv_mass[j] : 0.0;
    const double rot = params_.include_rotation ? 1.0 : 0.0;
    const double ii = bi ? rot * p.inv_inertia[i] : 0.0, ij = bj ? rot * p.inv_inertia[j] : 0.0;
    const double ri = p.radius[i], rj = p.radius[j];
    // Normal: exact relaxation of du.n.
    const double wn = wi + wj;
    const double un = (p.vx[i] - p.vx[j]) * nx + (p.vy[i] - p.vy[j]) * ny;
    const double un_new = un * std::exp(-a.normal * wn * h);
    const double jn = (un_new - un) / wn;
    dissipated += 0.5 * (un * un - un_new * un_new) / wn;
    // Tangential: exact relaxation of the surface shear rate.
    const double wt = wi + wj + ri * ri * ii + rj * rj * ij;
    const double ut = (p.vx[i] - p.vx[j]) * tx + (p.vy[i] - p.vy[j]) * ty -
                      rot * (ri * p.omega[i] + rj * p.omega[j]);
    const double ut_new = ut * std::exp(-a.tangential * wt * h);
    const double jt = (ut_new - ut) / wt;
    dissipated += 0.5 * (ut * ut - ut_new * ut_new) / wt;
    const double jx = jn * nx + jt * tx, jy = jn * ny + jt * ty;
    p.vx[i] += wi * jx;
    p.vy[i] += wi * jy;
    p.omega[i] -= ii * ri * jt;
    p.vx[j] -= wj * jx;
    p.vy[j] -= wj * jy;
    p.omega[j] -= ij * rj * jt;
    // Walls: the pair map holds a wall grain fixed, so the bulk grain gains -D plus the work
    // of the wall's velocity. Along x that velocity is imposed: work fed from outside. Along y
    // the top wall is a free body that takes the impulse (momentum conservation), and its
    // kinetic energy, in the ledger's stored energy, pays for that work (up to jy^2/2M).
    if (!bi) injected_ -= jx * p.vx[i];
    if (!bj) injected_ += jx * p.vx[j];
    if (p.kind[i] == Kind::top_wall) s.walls.top.vy += top_inv_mass * jy;
    if (p.kind[j] == Kind::top_wall) s.walls.top.vy -= top_inv_mass * jy;
    impulse_n_[k] += jn;
    impulse_t_[k] += jt;
  }
  active_ = active;
  return dissipated;
}

double Lubrication::relax(Scene& s, double dt) {
  if (list_.needs_rebuild(s.particles, s.box)) list_.build(s.particles, s.box);
  impulse_n_.assign(list_.size(), 0.0);
  impulse_t_.assign(list_.size(), 0.0);
  injected_ = 0.0;
  const double e = sweep(s, 0.5 * dt, true) + sweep(s, 0.5 * dt, false);
  s.walls.place_grains(s.particles, s.box);
  return e;
}

}  // namespace densus
