#include "engine/integrator.hpp"

#include <algorithm>
#include <cmath>

#include "engine/contact_forces.hpp"
#include "engine/lubrication.hpp"
#include "engine/scene.hpp"
#include "engine/simd.hpp"
#include "engine/units.hpp"

namespace densus {

void StepPipeline::add(std::unique_ptr<ForceTerm> term) {
  if (auto* contacts = dynamic_cast<ContactForces*>(term.get())) contacts->set_threads(threads_);
  terms.push_back(std::move(term));
  power.push_back(0.0);
}

void StepPipeline::set_threads(const Threads& t) {
  threads_ = t;
  for (auto& term : terms)
    if (auto* contacts = dynamic_cast<ContactForces*>(term.get())) contacts->set_threads(t);
}

double smallest_contact_time(const LudingParams& c, double d_min) {
  const double m12 = reduced_mass(d_min, d_min);
  const double tc = contact_time(c.kn, c.beta_n, m12);
  return std::isfinite(tc) ? tc : pi * std::sqrt(m12 / c.kn);
}

double contact_limited_dt(const LudingParams& c, double d_min, double fraction) {
  return fraction * smallest_contact_time(c, d_min);
}

namespace {
/// compute_forces without the clear, for a caller that has already zeroed s.forces.
void accumulate_forces(Scene& s, StepPipeline& pipeline) {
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
}  // namespace

void compute_forces(Scene& s, StepPipeline& pipeline) {
  s.forces.clear();
  accumulate_forces(s, pipeline);
}

namespace {

// The plain kicks (dry translation, and rotation in every step), one component at a time: loops
// over __restrict pointer parameters, so that GCC vectorises them (it drops the __restrict of
// local pointers once inlined into advance, and the vectors' data pointers would otherwise be
// reloaded after every store).
/// v = saved + f inv h: the closing kick from the saved half step (the same arithmetic as
/// restoring v = saved, then v += f inv h).
DENSUS_SIMD_CLONES
void kick_from(std::size_t n, double h, double* __restrict v, const double* __restrict saved,
               const double* __restrict f, const double* __restrict inv) {
  for (std::size_t i = 0; i < n; ++i) v[i] = saved[i] + f[i] * inv[i] * h;
}

// The dry step's opening (steps 1, 3 and 4: half kick, drift, predictor) in one pass per
// component instead of three, with the same arithmetic, so bit-identical to the separate loops:
//   dv = f inv h;  saved = v + dv (half step);  q += saved dt;  v = saved + dv (predicted);
//   f = 0, since the predictor is the last reader of F(t) (the forces are recomputed next).
/// x component: the drift folds x into [0, lx) as Box::fold_x, written as a select of the shift
/// so that GCC vectorises it (x - lx, x + lx or x - 0: the same bits as fold_x).
DENSUS_SIMD_CLONES
void open_x(std::size_t n, double h, double dt, double lx, double* __restrict x,
            double* __restrict v, double* __restrict saved, double* __restrict f,
            const double* __restrict inv) {
  for (std::size_t i = 0; i < n; ++i) {
    const double dv = f[i] * inv[i] * h;
    const double vh = v[i] + dv;
    const double xn = x[i] + vh * dt;
    double shift = 0.0;
    if (xn >= lx) shift = lx;
    if (xn < 0.0) shift = -lx;
    x[i] = xn - shift;
    saved[i] = vh;
    v[i] = vh + dv;
    f[i] = 0.0;
  }
}
/// y component.
DENSUS_SIMD_CLONES
void open_y(std::size_t n, double h, double dt, double* __restrict y, double* __restrict v,
            double* __restrict saved, double* __restrict f, const double* __restrict inv) {
  for (std::size_t i = 0; i < n; ++i) {
    const double dv = f[i] * inv[i] * h;
    const double vh = v[i] + dv;
    y[i] += vh * dt;
    saved[i] = vh;
    v[i] = vh + dv;
    f[i] = 0.0;
  }
}
/// Rotation: kicks only (the orientation is not tracked); no drag on it in the paper, so the wet
/// step uses it too.
DENSUS_SIMD_CLONES
void open_rotation(std::size_t n, double h, double* __restrict w, double* __restrict saved,
                   double* __restrict torque, const double* __restrict inv) {
  for (std::size_t i = 0; i < n; ++i) {
    const double dw = torque[i] * inv[i] * h;
    const double wh = w[i] + dw;
    saved[i] = wh;
    w[i] = wh + dw;
    torque[i] = 0.0;
  }
}

/// Steps 1-3 for the wall bodies: the top wall's opening half kick (its velocity saved for
/// step 7), the imposed shear velocities, the drift. The top wall's two half kicks use F(t)
/// (top.fy), so they commute with the grains'; its predictor kick is the caller's.
void open_walls(Scene& s, double dt) {
  Walls& w = s.walls;
  w.top.vy += w.top_acceleration(s.box) * (0.5 * dt);
  s.half_step.top_vy = w.top.vy;
  w.impose_shear_velocity();
  for (WallBody* body : {&w.bottom, &w.top}) {
    body->x += body->vx * dt;
    body->y += body->vy * dt;
  }
}

/// Zeroes the forces of the wall grains, outside the bulk range (the open passes zero the
/// bulk's).
void clear_wall_grain_forces(const Particles& p, Forces& f) {
  for (std::vector<double>* a : {&f.fx, &f.fy, &f.torque}) {
    std::fill(a->begin(), a->begin() + p.bulk_begin, 0.0);
    std::fill(a->begin() + p.bulk_end, a->end(), 0.0);
  }
}

/// Steps 1-4 of the dry step for the bulk grains and the wall bodies, leaving s.forces zero.
void dry_open_step(Scene& s, double dt, int threads) {
  const double h = 0.5 * dt;
  Particles& p = s.particles;
  Forces& f = s.forces;
  HalfStep& half = s.half_step;
  Walls& w = s.walls;
  const std::size_t b = p.bulk_begin, n = p.bulk_end - p.bulk_begin;
  half.vx.resize(n);
  half.vy.resize(n);
  half.omega.resize(n);
  open_walls(s, dt);
  w.top.vy += w.top_acceleration(s.box) * h;
  for_chunks(n, threads, [&](std::size_t lo, std::size_t hi) {  // grains lo..hi of the bulk
    const std::size_t m = hi - lo, g = b + lo;
    open_x(m, h, dt, s.box.lx, p.x.data() + g, p.vx.data() + g, half.vx.data() + lo,
           f.fx.data() + g, p.inv_mass.data() + g);
    open_y(m, h, dt, p.y.data() + g, p.vy.data() + g, half.vy.data() + lo, f.fy.data() + g,
           p.inv_mass.data() + g);
    open_rotation(m, h, p.omega.data() + g, half.omega.data() + lo, f.torque.data() + g,
                  p.inv_inertia.data() + g);
  });
  clear_wall_grain_forces(p, f);
}

void dry_kick_from(Particles& p, const Forces& f, double h, const HalfStep& half, int threads) {
  const std::size_t b = p.bulk_begin, n = p.bulk_end - p.bulk_begin;
  for_chunks(n, threads, [&](std::size_t lo, std::size_t hi) {
    const std::size_t m = hi - lo, g = b + lo;
    kick_from(m, h, p.vx.data() + g, half.vx.data() + lo, f.fx.data() + g,
              p.inv_mass.data() + g);
    kick_from(m, h, p.vy.data() + g, half.vy.data() + lo, f.fy.data() + g,
              p.inv_mass.data() + g);
    kick_from(m, h, p.omega.data() + g, half.omega.data() + lo, f.torque.data() + g,
              p.inv_inertia.data() + g);
  });
}

/// Renumbers the bulk grains in cell order (NeighbourList::sort_due), in the middle of a dry
/// step: every per-grain array follows (grains, forces, the saved half-step velocities, the
/// neighbour list with its history). The wall grains keep their indices. Only in the dry
/// step: FluidCoupling and Lubrication keep per-grain and per-pair state of their own.
void sort_bulk_grains(Scene& s) {
  Particles& p = s.particles;
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  const std::vector<std::uint32_t> order =
      spatial_order(p, s.box, 2.0 * rmax + s.neighbours.skin());
  const std::size_t b = p.bulk_begin;
  std::vector<std::uint32_t> new_index(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) new_index[i] = static_cast<std::uint32_t>(i);
  for (std::size_t k = 0; k < order.size(); ++k)
    new_index[order[k]] = static_cast<std::uint32_t>(b + k);
  p.permute_bulk(order);
  s.forces.permute_bulk(b, order);
  std::vector<std::uint32_t> half_order(order.size());  // the half step is indexed from b
  for (std::size_t k = 0; k < order.size(); ++k) half_order[k] = order[k] - b;
  for (auto* v : {&s.half_step.vx, &s.half_step.vy, &s.half_step.omega})
    permute_range(*v, 0, half_order);
  s.neighbours.renumber(new_index);
}

/// Steps 1-4 of the wet step: as dry_open_step, with the grains' translation in
/// FluidCoupling::open_step (the exact drag; the profile synced to the walls between its
/// kicks); the rotation has no drag in the paper and keeps the dry pass.
void wet_open_step(Scene& s, FluidCoupling& fluid, double dt) {
  const double h = 0.5 * dt;
  Particles& p = s.particles;
  Forces& f = s.forces;
  HalfStep& half = s.half_step;
  Walls& w = s.walls;
  const std::size_t b = p.bulk_begin, n = p.bulk_end - p.bulk_begin;
  open_walls(s, dt);
  fluid.open_step(s, half);  // syncs the profile to the moved walls: before the top wall's
  w.top.vy += w.top_acceleration(s.box) * h;  // predictor kick (the dilation reads its v_y)
  half.omega.resize(n);
  open_rotation(n, h, p.omega.data() + b, half.omega.data(), f.torque.data() + b,
                p.inv_inertia.data() + b);
  clear_wall_grain_forces(p, f);
}

/// Step 7 of the wet step: the translation from the saved half step in
/// FluidCoupling::close_step, the rotation as in dry_kick_from.
void wet_kick_from(Scene& s, FluidCoupling& fluid, double h) {
  Particles& p = s.particles;
  const Forces& f = s.forces;
  const HalfStep& half = s.half_step;
  fluid.close_step(s, half);
  const std::size_t b = p.bulk_begin;
  kick_from(p.bulk_end - b, h, p.omega.data() + b, half.omega.data(), f.torque.data() + b,
            p.inv_inertia.data() + b);
}
}  // namespace

void advance(Scene& s, StepPipeline& pipeline) {
  const double dt = s.dt;
  Particles& p = s.particles;
  FluidCoupling* fluid = pipeline.fluid.get();
  const int threads = pipeline.threads().for_particles(p.size());
  // Dashpots need the velocity at the end of the step: predict it with the old forces, then
  // correct from the half-step velocity with the new ones. This keeps velocity-dependent
  // forces second order (the half-step velocity alone would lag by dt/2: first order).
  HalfStep& half = s.half_step;
  if (fluid)  // the same fused passes, with the exact drag kick
    wet_open_step(s, *fluid, dt);
  else  // dry: kick, drift, save and predictor in one pass (bit-identical), forces cleared
    dry_open_step(s, dt, threads);
  s.walls.place_grains(p, s.box, threads);
  if (s.neighbours.needs_rebuild(p, s.box, threads)) {
    if (!fluid && !pipeline.lubrication && s.neighbours.sort_due(bulk_count(s)))
      sort_bulk_grains(s);
    s.neighbours.build(p, s.box, threads);
  }
  accumulate_forces(s, pipeline);  // the open step left the forces zero
  s.walls.top.vy = half.top_vy;
  if (fluid)  // the restore is fused into the closing kick (bit-identical)
    wet_kick_from(s, *fluid, 0.5 * dt);
  else
    dry_kick_from(p, s.forces, 0.5 * dt, half, threads);
  s.walls.top.vy += s.walls.top_acceleration(s.box) * (0.5 * dt);
  s.walls.place_grains(p, s.box, threads);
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
