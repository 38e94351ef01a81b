#include "engine/lubrication.hpp"

#include <cmath>
#include <stdexcept>

#include "engine/scene.hpp"
#include "engine/simd.hpp"
#include "engine/units.hpp"

namespace densus {

void LubricationParams::validate() const {
  if (!(viscosity >= 0.0)) throw std::invalid_argument("lubrication: viscosity must be >= 0");
  if (!(delta > 0.0)) throw std::invalid_argument("lubrication: delta must be > 0");
}

FilmCoefficients film_coefficients(const LubricationParams& p, double ri, double rj, double gap) {
  if (gap >= 0.5 * (ri + rj)) return {0.0, 0.0};  // h > (d_i + d_j)/4: truncated
  return film_coefficients_inside(p, ri, rj, gap);
}

Lubrication::Lubrication(const LubricationParams& params, double d_max, double skin)
    : params_(params), list_(skin, 0.5 * d_max) {  // range: the largest cutoff (d_i+d_j)/4
  params_.validate();
}

void Lubrication::Films::resize(std::size_t n) {
  k.resize(n);
  for (auto* v : {&dx, &dy, &dist, &radius_i, &radius_j, &nx, &ny, &wi, &wj, &spin_i, &spin_j,
                  &lever_i, &lever_j, &mass_n, &mass_t, &decay_n, &decay_t})
    v->resize(n);
}

namespace {
/// Pass 2 of prepare over the films [0, n): their coefficients (PRL Eqs. 2-3), effective masses
/// and decays over h, from pass 1's geometry and masses. Arithmetic only, on contiguous arrays:
/// it vectorises (the log and exp of engine/reproducible_math.hpp: the same bits in every clone).
DENSUS_SIMD_CLONES void film_decays(
    const LubricationParams params, double h, double rot, std::size_t n,
    const double* __restrict dx, const double* __restrict dy, const double* __restrict dist,
    const double* __restrict radius_i, const double* __restrict radius_j,
    const double* __restrict wi, const double* __restrict wj, const double* __restrict spin_i,
    const double* __restrict spin_j, double* __restrict nx, double* __restrict ny,
    double* __restrict lever_i, double* __restrict lever_j, double* __restrict mass_n,
    double* __restrict mass_t, double* __restrict decay_n, double* __restrict decay_t) {
  for (std::size_t q = 0; q < n; ++q) {
    const double ri = radius_i[q], rj = radius_j[q];
    nx[q] = dx[q] / dist[q];
    ny[q] = dy[q] / dist[q];
    lever_i[q] = rot * ri;
    lever_j[q] = rot * rj;
    const double wn = wi[q] + wj[q];
    const double wt = wn + ri * spin_i[q] + rj * spin_j[q];
    mass_n[q] = 1.0 / wn;
    mass_t[q] = 1.0 / wt;
    const FilmCoefficients a = film_coefficients_inside(params, ri, rj, dist[q] - ri - rj);
    decay_n[q] = exp_nonpositive(-a.normal * wn * h);
    decay_t[q] = exp_nonpositive(-a.tangential * wt * h);
  }
}
}  // namespace

void Lubrication::prepare(const Scene& s, double h) {
  const Particles& p = s.particles;
  Films& f = films_;
  f.resize(list_.size());
  const double rot = params_.include_rotation ? 1.0 : 0.0;
  // Pass 1: the listed pairs inside the cutoff, in list order (branch-free: every pair is
  // written at slot `count`, which moves on only for a film), with the grains' data the films
  // need. Wall grains have infinite mass here (wi = spin_i = 0).
  std::size_t count = 0;
  for (std::size_t k = 0; k < list_.size(); ++k) {
    const std::uint32_t i = list_.first[k], j = list_.second[k];
    const double dx = s.box.wrap_dx(p.x[i] - p.x[j]), dy = p.y[i] - p.y[j];
    const double dist = std::sqrt(dx * dx + dy * dy);
    const double ri = p.radius[i], rj = p.radius[j];
    const bool bi = p.kind[i] == Kind::bulk, bj = p.kind[j] == Kind::bulk;
    f.k[count] = static_cast<std::uint32_t>(k);
    f.dx[count] = dx;
    f.dy[count] = dy;
    f.dist[count] = dist;
    f.radius_i[count] = ri;
    f.radius_j[count] = rj;
    f.wi[count] = bi ? p.inv_mass[i] : 0.0;
    f.wj[count] = bj ? p.inv_mass[j] : 0.0;
    f.spin_i[count] = ri * (bi ? rot * p.inv_inertia[i] : 0.0);
    f.spin_j[count] = rj * (bj ? rot * p.inv_inertia[j] : 0.0);
    count += dist - ri - rj < 0.5 * (ri + rj);  // h < (d_i + d_j)/4: a film
  }
  f.count = count;
  film_decays(params_, h, rot, count, f.dx.data(), f.dy.data(), f.dist.data(), f.radius_i.data(),
              f.radius_j.data(), f.wi.data(), f.wj.data(), f.spin_i.data(), f.spin_j.data(),
              f.nx.data(), f.ny.data(), f.lever_i.data(), f.lever_j.data(), f.mass_n.data(),
              f.mass_t.data(), f.decay_n.data(), f.decay_t.data());
}

double Lubrication::sweep(Scene& s, bool forward) {
  Particles& p = s.particles;
  const Films& f = films_;
  const std::size_t n = f.count;
  double dissipated = 0.0;
  const double top_inv_mass = s.walls.top.mass > 0.0 ? 1.0 / s.walls.top.mass : 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    const std::size_t q = forward ? c : n - 1 - c;
    const std::uint32_t k = f.k[q], i = list_.first[k], j = list_.second[k];
    const double nx = f.nx[q], ny = f.ny[q], tx = -ny, ty = nx;
    // Normal: exact relaxation of du.n.
    const double un = (p.vx[i] - p.vx[j]) * nx + (p.vy[i] - p.vy[j]) * ny;
    const double un_new = un * f.decay_n[q];
    const double jn = (un_new - un) * f.mass_n[q];
    dissipated += 0.5 * (un * un - un_new * un_new) * f.mass_n[q];
    // Tangential: exact relaxation of the surface shear rate.
    const double ut = (p.vx[i] - p.vx[j]) * tx + (p.vy[i] - p.vy[j]) * ty -
                      (f.lever_i[q] * p.omega[i] + f.lever_j[q] * p.omega[j]);
    const double ut_new = ut * f.decay_t[q];
    const double jt = (ut_new - ut) * f.mass_t[q];
    dissipated += 0.5 * (ut * ut - ut_new * ut_new) * f.mass_t[q];
    const double jx = jn * nx + jt * tx, jy = jn * ny + jt * ty;
    const double wi = f.wi[q], wj = f.wj[q];
    p.vx[i] += wi * jx;
    p.vy[i] += wi * jy;
    p.omega[i] -= f.spin_i[q] * jt;
    p.vx[j] -= wj * jx;
    p.vy[j] -= wj * jy;
    p.omega[j] -= f.spin_j[q] * jt;
    // Walls: the pair map holds a wall grain fixed, so the bulk grain gains -D plus the work
    // of the wall's velocity. Along x that velocity is imposed: work fed from outside. Along y
    // the top wall is a free body that takes the impulse (momentum conservation), and its
    // kinetic energy, in the ledger's stored energy, pays for that work (up to jy^2/2M).
    if (wi == 0.0) injected_ -= jx * p.vx[i];
    if (wj == 0.0) injected_ += jx * p.vx[j];
    if (p.kind[i] == Kind::top_wall) s.walls.top.vy += top_inv_mass * jy;
    if (p.kind[j] == Kind::top_wall) s.walls.top.vy -= top_inv_mass * jy;
    impulse_n_[k] += jn;
    impulse_t_[k] += jt;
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
