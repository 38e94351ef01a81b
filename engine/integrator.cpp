#include "engine/integrator.hpp"

#include <algorithm>
#include <cmath>

#include "engine/lubrication.hpp"
#include "engine/scene.hpp"
#include "engine/units.hpp"

namespace densus {

void StepPipeline::add(std::unique_ptr<ForceTerm> term) {
  terms.push_back(std::move(term));
  power.push_back(0.0);
}

double smallest_contact_time(const LudingParams& c, double d_min) {
  const double m12 = reduced_mass(d_min, d_min);
  const double tc = contact_time(c.kn, c.beta_n, m12);
  return std::isfinite(tc) ? tc : pi * std::sqrt(m12 / c.kn);
}

double contact_limited_dt(const LudingParams& c, double d_min, double fraction) {
  return fraction * smallest_contact_time(c, d_min);
}

void compute_forces(Scene& s, StepPipeline& pipeline) {
  s.forces.clear();
  for (std::size_t k = 0; k < pipeline.terms.size(); ++k)
    pipeline.power[k] = pipeline.terms[k]->accumulate(s);
  Walls& w = s.walls;
  w.collect_forces(s.forces);
  pipeline.injected_power = -(w.bottom.fx * w.bottom.vx + w.top.fx * w.top.vx) -
                            w.pressure * s.box.lx * w.top.vy;
  if (pipeline.fluid) {
    FluidCoupling& fluid = *pipeline.fluid;
    fluid.sync_walls(s);
    pipeline.injected_power += fluid.wall_power(s);
    pipeline.fluid_power = fluid.dissipated_power();
  }
}

namespace {
/// Which half kick of the step: the real trajectory (ledger and fluid deposits) or the predictor.
enum class Kick : bool { predict = false, record = true };

// The dry kicks, one component at a time: loops over __restrict pointer parameters, so that GCC
// vectorises them (it drops the __restrict of local pointers once inlined into advance, and the
// vectors' data pointers would otherwise be reloaded after every store).
/// v += f inv h
void kick(std::size_t n, double h, double* __restrict v, const double* __restrict f,
          const double* __restrict inv) {
  for (std::size_t i = 0; i < n; ++i) v[i] += f[i] * inv[i] * h;
}
/// saved = v, then v += f inv h: the predictor kick fused with the save of the half step.
void kick_saving(std::size_t n, double h, double* __restrict v, double* __restrict saved,
                 const double* __restrict f, const double* __restrict inv) {
  for (std::size_t i = 0; i < n; ++i) {
    saved[i] = v[i];
    v[i] += f[i] * inv[i] * h;
  }
}
/// v = saved + f inv h: the closing kick from the saved half step (the same arithmetic as
/// restoring v = saved, then v += f inv h).
void kick_from(std::size_t n, double h, double* __restrict v, const double* __restrict saved,
               const double* __restrict f, const double* __restrict inv) {
  for (std::size_t i = 0; i < n; ++i) v[i] = saved[i] + f[i] * inv[i] * h;
}

void dry_kick(Particles& p, const Forces& f, double h) {
  const std::size_t b = p.bulk_begin, n = p.bulk_end - p.bulk_begin;
  kick(n, h, p.vx.data() + b, f.fx.data() + b, p.inv_mass.data() + b);
  kick(n, h, p.vy.data() + b, f.fy.data() + b, p.inv_mass.data() + b);
  kick(n, h, p.omega.data() + b, f.torque.data() + b, p.inv_inertia.data() + b);
}

void dry_kick_saving(Particles& p, const Forces& f, double h, HalfStep& half) {
  const std::size_t b = p.bulk_begin, n = p.bulk_end - p.bulk_begin;
  half.vx.resize(n);
  half.vy.resize(n);
  half.omega.resize(n);
  kick_saving(n, h, p.vx.data() + b, half.vx.data(), f.fx.data() + b, p.inv_mass.data() + b);
  kick_saving(n, h, p.vy.data() + b, half.vy.data(), f.fy.data() + b, p.inv_mass.data() + b);
  kick_saving(n, h, p.omega.data() + b, half.omega.data(), f.torque.data() + b,
              p.inv_inertia.data() + b);
}

void dry_kick_from(Particles& p, const Forces& f, double h, const HalfStep& half) {
  const std::size_t b = p.bulk_begin, n = p.bulk_end - p.bulk_begin;
  kick_from(n, h, p.vx.data() + b, half.vx.data(), f.fx.data() + b, p.inv_mass.data() + b);
  kick_from(n, h, p.vy.data() + b, half.vy.data(), f.fy.data() + b, p.inv_mass.data() + b);
  kick_from(n, h, p.omega.data() + b, half.omega.data(), f.torque.data() + b,
            p.inv_inertia.data() + b);
}

/// x = fold(x + v dt) over n grains: Box::fold_x written as a select of the shift, so that GCC
/// vectorises it (x - lx, x - (-lx) = x + lx or x - 0 = x: the same bits as fold_x).
void drift_x(std::size_t n, double dt, double lx, double* __restrict x,
             const double* __restrict v) {
  for (std::size_t i = 0; i < n; ++i) {
    const double xn = x[i] + v[i] * dt;
    double shift = 0.0;
    if (xn >= lx) shift = lx;
    if (xn < 0.0) shift = -lx;
    x[i] = xn - shift;
  }
}
/// y += v dt over n grains.
void drift_y(std::size_t n, double dt, double* __restrict y, const double* __restrict v) {
  for (std::size_t i = 0; i < n; ++i) y[i] += v[i] * dt;
}

void half_kick(Scene& s, FluidCoupling* fluid, double h, Kick kind) {
  Particles& p = s.particles;
  const Forces& f = s.forces;
  if (!fluid) {  // dry: the plain kick
    dry_kick(p, f, h);
  } else {  // translation with the exact drag; no rotational drag in the paper
    fluid->kick(s, h, kind == Kick::record);
    const std::size_t b = p.bulk_begin;
    kick(p.bulk_end - b, h, p.omega.data() + b, f.torque.data() + b, p.inv_inertia.data() + b);
  }
  s.walls.top.vy += s.walls.top_acceleration(s.box) * h;
}

void drift(Scene& s, double dt) {
  Particles& p = s.particles;
  const std::size_t b = p.bulk_begin, n = p.bulk_end - p.bulk_begin;
  drift_x(n, dt, s.box.lx, p.x.data() + b, p.vx.data() + b);
  drift_y(n, dt, p.y.data() + b, p.vy.data() + b);
  Walls& w = s.walls;
  for (WallBody* b : {&w.bottom, &w.top}) {
    b->x += b->vx * dt;
    b->y += b->vy * dt;
  }
}
}  // namespace

void advance(Scene& s, StepPipeline& pipeline) {
  const double dt = s.dt;
  Particles& p = s.particles;
  FluidCoupling* fluid = pipeline.fluid.get();
  half_kick(s, fluid, 0.5 * dt, Kick::record);
  s.walls.impose_shear_velocity();
  drift(s, dt);
  if (fluid) fluid->sync_walls(s);
  // Dashpots need the velocity at the end of the step: predict it with the old forces, then
  // correct from the half-step velocity with the new ones. This keeps velocity-dependent
  // forces second order (the half-step velocity alone would lag by dt/2: first order).
  HalfStep& half = s.half_step;
  half.top_vy = s.walls.top.vy;
  if (fluid) {
    half.vx.assign(p.vx.begin() + p.bulk_begin, p.vx.begin() + p.bulk_end);
    half.vy.assign(p.vy.begin() + p.bulk_begin, p.vy.begin() + p.bulk_end);
    half.omega.assign(p.omega.begin() + p.bulk_begin, p.omega.begin() + p.bulk_end);
    half_kick(s, fluid, 0.5 * dt, Kick::predict);
  } else {  // dry: the save is fused into the predictor kick (bit-identical)
    dry_kick_saving(p, s.forces, 0.5 * dt, half);
    s.walls.top.vy += s.walls.top_acceleration(s.box) * (0.5 * dt);
  }
  s.walls.place_grains(p, s.box);
  if (s.neighbours.needs_rebuild(p, s.box)) s.neighbours.build(p, s.box);
  compute_forces(s, pipeline);
  s.walls.top.vy = half.top_vy;
  if (fluid) {
    std::copy(half.vx.begin(), half.vx.end(), p.vx.begin() + p.bulk_begin);
    std::copy(half.vy.begin(), half.vy.end(), p.vy.begin() + p.bulk_begin);
    std::copy(half.omega.begin(), half.omega.end(), p.omega.begin() + p.bulk_begin);
    half_kick(s, fluid, 0.5 * dt, Kick::record);
  } else {  // dry: the restore is fused into the closing kick (bit-identical)
    dry_kick_from(p, s.forces, 0.5 * dt, half);
    s.walls.top.vy += s.walls.top_acceleration(s.box) * (0.5 * dt);
  }
  s.walls.place_grains(p, s.box);
  if (fluid) {
    fluid->end_step(s);
    pipeline.drag_power = fluid->drag_power();
  }
  if (pipeline.lubrication) {  // film impulses: exact pairwise relaxation (lubrication.hpp)
    pipeline.lubrication_power = pipeline.lubrication->relax(s, dt) / dt;
    pipeline.injected_power += pipeline.lubrication->injected_energy() / dt;
  }
  s.time += dt;
  s.strain += s.walls.shear_rate * dt;
  ++s.step;
}

double kinetic_energy(const Scene& s) {
  const Particles& p = s.particles;
  double e = 0.0;
  for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) {
    e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) +
         0.5 * p.omega[i] * p.omega[i] / p.inv_inertia[i];
  }
  return e;
}

std::size_t bulk_count(const Scene& s) {
  return s.particles.bulk_end - s.particles.bulk_begin;
}

}  // namespace densus
