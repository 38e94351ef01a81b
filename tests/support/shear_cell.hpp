#pragma once
// A jammed shear cell for physics tests, dry or wet, and the energy ledger of a window of steps
// (integrator.hpp): walls -> contacts + drag + films + fluid + change of stored energy.
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <utility>

#include "engine/contact_forces.hpp"
#include "engine/preparation.hpp"

namespace densus::scenes {

struct ShearCellSpec {
  std::size_t n_grains = 200;
  std::uint64_t seed = 7;
  double kn = 1e4, restitution = 0.9, mu_p = 0.4;
  double dt_fraction = 0.02;
  double viscosity = 0.0;            ///< eta_f; 0 = dry
  bool films = false;                ///< lubrication
  double film_delta = 0.05;          ///< lubrication regularisation [d]
  FluidParams fluid;                 ///< profile settings (its viscosity is set from above)
  double fluid_viscosity_factor = 1.0;  ///< the profile's viscosity / the drag's (paper: 1)
  double shear_rate = 0.01;
  double pressure_after_start = 1.0;  ///< imposed P once the shear starts (a jump if != 1)
  /// Applied to the loose cell before compression (e.g. to plant an overlap); may be empty.
  std::function<void(Scene&)> before_compress;
};

/// The cell, compressed dry to a jammed packing, then with the shear and the fluid terms on.
struct ShearCell {
  LudingParams contact;
  Scene s;
  StepPipeline pipeline;

  /// The jammed packing of `spec` (its grains, seed, contact law and dt), compressed dry:
  /// several cells may start from one copy of it.
  static Scene jammed(const ShearCellSpec& spec) {
    const LudingParams law = luding_from_restitution(spec.kn, spec.restitution, spec.mu_p);
    CellParams cp;
    cp.n_grains = spec.n_grains;
    cp.seed = spec.seed;
    Scene s = make_shear_cell(cp);
    s.dt = contact_limited_dt(law, cp.d_min, spec.dt_fraction);
    StepPipeline dry;
    dry.add(std::make_unique<ContactForces>(law));
    if (spec.before_compress) spec.before_compress(s);
    compress_to_jammed(s, dry, CompressParams{});
    return s;
  }

  explicit ShearCell(const ShearCellSpec& spec) : ShearCell(spec, jammed(spec)) {}

  /// Starts from `jammed_scene`, a packing made by jammed() with the same spec.
  ShearCell(const ShearCellSpec& spec, Scene jammed_scene)
      : contact(luding_from_restitution(spec.kn, spec.restitution, spec.mu_p)),
        s(std::move(jammed_scene)) {
    pipeline.add(std::make_unique<ContactForces>(contact));
    start_shear(s, pipeline, spec.shear_rate);
    if (spec.viscosity > 0.0) {
      FluidParams fluid = spec.fluid;
      fluid.viscosity = spec.viscosity * spec.fluid_viscosity_factor;
      pipeline.fluid = make_fluid_coupling(fluid, DragParams{spec.viscosity}, s);
      if (spec.films) {
        LubricationParams lp;
        lp.viscosity = spec.viscosity;
        lp.delta = spec.film_delta;
        pipeline.lubrication = std::make_unique<Lubrication>(lp);
      }
      compute_forces(s, pipeline);
    }
    s.walls.pressure = spec.pressure_after_start;
  }
  const ContactForces& contacts() const { return *pipeline.find<ContactForces>(); }
  /// Grains' kinetic energy, contacts' elastic energy, the top wall's y-motion (the load's
  /// work is in injected_power, so P L_x y_top is not counted again).
  double stored() const {
    const WallBody& top = s.walls.top;
    return kinetic_energy(s) + contact_elastic_energy(s, contact) + 0.5 * top.mass * top.vy * top.vy;
  }
  bool finite() const {
    const Particles& p = s.particles;
    for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i)
      if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.vx[i]) ||
          !std::isfinite(p.vy[i]) || !std::isfinite(p.omega[i]))
        return false;
    return std::isfinite(s.walls.top.y) && std::isfinite(s.walls.top.vy);
  }
};

/// Time integrals over a window of steps.
struct LedgerWindow {
  double injected = 0, dissipated = 0, stored_change = 0;
  double max_overlap = 0;
  double top_shear = 0, top_load = 0;  ///< time integrals of -F_x and F_y on the top wall
  bool finite = true;
  /// (injected - dissipated - stored change) / injected.
  double residual() const { return (injected - dissipated - stored_change) / injected; }
  /// Wall friction tau/P over the window.
  double wall_mu() const { return top_shear / top_load; }
};

inline LedgerWindow run_ledger(ShearCell& c, long steps) {
  LedgerWindow w;
  const double e0 = c.stored();
  Scene& s = c.s;
  for (long k = 0; k < steps; ++k) {
    advance(s, c.pipeline);
    const StepPipeline& pl = c.pipeline;
    double power = pl.drag_power + pl.fluid_power + pl.lubrication_power;
    for (double p : pl.power) power += p;
    w.injected += pl.injected_power * s.dt;
    w.dissipated += power * s.dt;
    w.top_shear += -s.walls.top.fx * s.dt;
    w.top_load += s.walls.top.fy * s.dt;
    w.max_overlap = std::max(w.max_overlap, c.contacts().max_relative_overlap);
    if (k % 1000 == 0 && !c.finite()) {
      w.finite = false;
      return w;
    }
  }
  w.finite = c.finite();
  w.stored_change = c.stored() - e0;
  return w;
}

}  // namespace densus::scenes
