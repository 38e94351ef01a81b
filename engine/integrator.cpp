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

void half_kick(Scene& s, FluidCoupling* fluid, double h, Kick kind) {
  Particles& p = s.particles;
  const Forces& f = s.forces;
  if (!fluid) {  // dry: the plain kick
    for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) {
      p.vx[i] += f.fx[i] * p.inv_mass[i] * h;
      p.vy[i] += f.fy[i] * p.inv_mass[i] * h;
      p.omega[i] += f.torque[i] * p.inv_inertia[i] * h;
    }
  } else {  // translation with the exact drag; no rotational drag in the paper
    fluid->kick(s, h, kind == Kick::record);
    for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i)
      p.omega[i] += f.torque[i] * p.inv_inertia[i] * h;
  }
  s.walls.top.vy += s.walls.top_acceleration(s.box) * h;
}

void drift(Scene& s, double dt) {
  Particles& p = s.particles;
  for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) {
    p.x[i] = s.box.fold_x(p.x[i] + p.vx[i] * dt);
    p.y[i] += p.vy[i] * dt;
  }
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
  half.vx.assign(p.vx.begin() + p.bulk_begin, p.vx.begin() + p.bulk_end);
  half.vy.assign(p.vy.begin() + p.bulk_begin, p.vy.begin() + p.bulk_end);
  half.omega.assign(p.omega.begin() + p.bulk_begin, p.omega.begin() + p.bulk_end);
  half.top_vy = s.walls.top.vy;
  half_kick(s, fluid, 0.5 * dt, Kick::predict);
  s.walls.place_grains(p, s.box);
  if (s.neighbours.needs_rebuild(p, s.box)) s.neighbours.build(p, s.box);
  compute_forces(s, pipeline);
  std::copy(half.vx.begin(), half.vx.end(), p.vx.begin() + p.bulk_begin);
  std::copy(half.vy.begin(), half.vy.end(), p.vy.begin() + p.bulk_begin);
  std::copy(half.omega.begin(), half.omega.end(), p.omega.begin() + p.bulk_begin);
  s.walls.top.vy = half.top_vy;
  half_kick(s, fluid, 0.5 * dt, Kick::record);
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
