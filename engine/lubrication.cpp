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

void Lubrication::prepare(const Scene& s, double h) {
  const Particles& p = s.particles;
  films_.clear();
  const double rot = params_.include_rotation ? 1.0 : 0.0;
  for (std::size_t k = 0; k < list_.size(); ++k) {
    const std::uint32_t i = list_.first[k], j = list_.second[k];
    const double dx = s.box.wrap_dx(p.x[i] - p.x[j]), dy = p.y[i] - p.y[j];
    const double dist = std::sqrt(dx * dx + dy * dy);
    const double ri = p.radius[i], rj = p.radius[j];
    const FilmCoefficients a = film_coefficients(params_, ri, rj, dist - ri - rj);
    if (a.normal == 0.0) continue;
    Film f;
    f.k = static_cast<std::uint32_t>(k);
    f.nx = dx / dist;
    f.ny = dy / dist;
    const bool bi = p.kind[i] == Kind::bulk, bj = p.kind[j] == Kind::bulk;
    f.wi = bi ? p.inv_mass[i] : 0.0;
    f.wj = bj ? p.inv_mass[j] : 0.0;
    f.ri = ri * (bi ? rot * p.inv_inertia[i] : 0.0);  // r_i/I_i: spin per unit impulse
    f.rj = rj * (bj ? rot * p.inv_inertia[j] : 0.0);
    f.lever_i = rot * ri;
    f.lever_j = rot * rj;
    f.wn = f.wi + f.wj;
    f.wt = f.wn + ri * f.ri + rj * f.rj;
    f.decay_n = std::exp(-a.normal * f.wn * h);
    f.decay_t = std::exp(-a.tangential * f.wt * h);
    films_.push_back(f);
  }
}

double Lubrication::sweep(Scene& s, bool forward) {
  Particles& p = s.particles;
  const std::size_t n = films_.size();
  double dissipated = 0.0;
  const double top_inv_mass = s.walls.top.mass > 0.0 ? 1.0 / s.walls.top.mass : 0.0;
  for (std::size_t q = 0; q < n; ++q) {
    const Film& f = films_[forward ? q : n - 1 - q];
    const std::uint32_t i = list_.first[f.k], j = list_.second[f.k];
    const double nx = f.nx, ny = f.ny, tx = -ny, ty = nx;
    // Normal: exact relaxation of du.n.
    const double un = (p.vx[i] - p.vx[j]) * nx + (p.vy[i] - p.vy[j]) * ny;
    const double un_new = un * f.decay_n;
    const double jn = (un_new - un) / f.wn;
    dissipated += 0.5 * (un * un - un_new * un_new) / f.wn;
    // Tangential: exact relaxation of the surface shear rate.
    const double ut = (p.vx[i] - p.vx[j]) * tx + (p.vy[i] - p.vy[j]) * ty -
                      (f.lever_i * p.omega[i] + f.lever_j * p.omega[j]);
    const double ut_new = ut * f.decay_t;
    const double jt = (ut_new - ut) / f.wt;
    dissipated += 0.5 * (ut * ut - ut_new * ut_new) / f.wt;
    const double jx = jn * nx + jt * tx, jy = jn * ny + jt * ty;
    p.vx[i] += f.wi * jx;
    p.vy[i] += f.wi * jy;
    p.omega[i] -= f.ri * jt;
    p.vx[j] -= f.wj * jx;
    p.vy[j] -= f.wj * jy;
    p.omega[j] -= f.rj * jt;
    // Walls: the pair map holds a wall grain fixed, so the bulk grain gains -D plus the work
    // of the wall's velocity. Along x that velocity is imposed: work fed from outside. Along y
    // the top wall is a free body that takes the impulse (momentum conservation), and its
    // kinetic energy, in the ledger's stored energy, pays for that work (up to jy^2/2M).
    if (f.wi == 0.0) injected_ -= jx * p.vx[i];
    if (f.wj == 0.0) injected_ += jx * p.vx[j];
    if (p.kind[i] == Kind::top_wall) s.walls.top.vy += top_inv_mass * jy;
    if (p.kind[j] == Kind::top_wall) s.walls.top.vy -= top_inv_mass * jy;
    impulse_n_[f.k] += jn;
    impulse_t_[f.k] += jt;
  }
  return dissipated;
}

std::map<std::string, std::vector<double>> Lubrication::state() const {
  return {{"first", std::vector<double>(list_.first.begin(), list_.first.end())},
          {"second", std::vector<double>(list_.second.begin(), list_.second.end())},
          {"history", list_.history},
          {"x_built", list_.x_built()},
          {"y_built", list_.y_built()},
          {"builds", {double(list_.builds())}}};
}

void Lubrication::restore(const std::map<std::string, std::vector<double>>& state) {
  auto field = [&](const char* name) -> const std::vector<double>& {
    const auto it = state.find(name);
    if (it == state.end())
      throw std::invalid_argument(std::string("Lubrication::restore: no field '") + name + "'");
    return it->second;
  };
  auto indices = [&](const char* name) {
    const std::vector<double>& v = field(name);
    return std::vector<std::uint32_t>(v.begin(), v.end());
  };
  list_.restore(indices("first"), indices("second"), field("history"), field("x_built"),
                field("y_built"), static_cast<std::size_t>(field("builds").at(0)));
}

double Lubrication::relax(Scene& s, double dt) {
  if (list_.needs_rebuild(s.particles, s.box)) list_.build(s.particles, s.box);
  impulse_n_.assign(list_.size(), 0.0);
  impulse_t_.assign(list_.size(), 0.0);
  injected_ = 0.0;
  // Positions do not change during the relaxation: the films' geometry, coefficients and
  // decay factors over dt/2 serve both sweeps.
  prepare(s, 0.5 * dt);
  const double e = sweep(s, true) + sweep(s, false);
  s.walls.place_grains(s.particles, s.box);
  return e;
}

}  // namespace densus
