#pragma once
// One time step: velocity Verlet for the bulk grains and the top wall's y-motion.
//
//   1. half kick   v += F/m dt/2, omega += T/I dt/2, top wall v_y += a dt/2
//   2. walls       impose V = gamma_dot H on the wall x-velocities
//   3. drift       x += v dt for grains and wall bodies; wall grains follow their body
//   4. predict     v(t+dt) ~ v(t+dt/2) + F(t)/m dt/2, for the dashpots (second order)
//   5. neighbours  rebuild when a grain moved more than skin/2 (dry runs of >= 4096 grains
//                  first renumber the bulk grains in cell order every 50 rebuilds)
//   6. forces      clear (fused into step 4, the last reader of F(t)), then every enabled
//                  term in order; sum the forces on the walls
//   7. half kick   v(t+dt) = v(t+dt/2) + F(t+dt)/m dt/2
//   8. fluid       (only with a fluid) close the drag ledger, advance the fluid profile
//   9. films       (only with lubrication) exact pairwise relaxation of the film forces over
//                  dt (engine/lubrication.hpp: unconditionally stable, exact energy ledger)
//
// With a fluid (StepPipeline::fluid, engine/fluid_coupling.hpp), the translational part of the
// three half kicks (1, 4, 7) is the exact exponential kick of m dv/dt = F + c_i (u_f(y_i) - v)
// with F held constant; rotation and the top wall keep the plain kick. Kicks 1 and 7 are the
// step's real trajectory: they fill the drag ledger and deposit their x-impulses into the
// fluid profile; the predictor (4) only predicts. The profile's walls follow the wall bodies
// after the drift and in compute_forces. Without a fluid the step is exactly the dry one.
//
// Stability: velocity Verlet is stable for dt < 2/omega_0 with omega_0 = sqrt(kn/m12), i.e.
// dt < (2/pi) t_c ~ 0.64 t_c for the stiffest (smallest) pair; a dashpot beta alone needs
// dt < 2 m12/beta. The default dt = t_c/50 (contact_limited_dt) is far inside both.
// Drag + Archimedes add no limit. An explicit drag update would need dt < 2 m/c (c = 3 pi eta_f
// /(1 - phi): dt < 4e-5 at eta_f = 10^3 for the smallest grain), but the exponential kick is
// exact for any c dt/m. Coupled to a harmonic contact (omega_0) it gives the one-step map of
// determinant E^2, E = exp(-x), x = c dt/(2m), and trace 1 + E^2 - (omega_0 dt)^2 psi1(x)
// (1 + E)/2, hence stability for omega_0 dt < 2 sqrt(x coth x), a bound that is >= 2 and grows
// with x: the drag only widens the contact limit (tests/unit/test_fluid_coupling.cpp runs
// omega_0 dt = 1.8 up to 1000 x the explicit drag limit). The convergence of the fluid profile's
// fixed-point iteration is a separate matter: the default semi-implicit solve contracts for any
// viscosity and averaging; the paper's explicit scheme rings (fluid_profile.hpp).
//
// Energy ledger (whole cell, per unit length along z), read after each step:
//   injected_power = -(F_bottom V_bottom + F_top V_top) - P L_x v_y^top    walls and load on grains
//                    + L_x (tau_f^top V_top - tau_f^bottom V_bottom)       walls on the fluid
//                    + films' wall work (Lubrication::injected_energy / dt)
//   dissipated     = sum(power) + drag_power + fluid_power + lubrication_power
//                    (Gamma_cont, ..., Gamma_d+A, Gamma_fluid of PRL Fig. 1)
//   stored         = kinetic (grains) + contact elastic + M (v_y^top)^2/2
//                    (not P L_x y_top: the load's work is already in injected_power)
//   d stored/dt    = injected_power - dissipated, up to the step's O(dt^2) error and the fluid's
//                    own balance, exact per solve with the semi-implicit profile
//                    (fluid_profile.hpp).
// Split: grains  injected - wall_power + to_grain_power = power[...] + drag_power + d stored/dt
//        fluid   wall_power = fluid_power + to_grain_power      (FluidCoupling accessors)
//
// Threads (engine/threads.hpp, StepPipeline::set_threads): above the size threshold the dry
// kicks and drift, needs_rebuild, the list build and the contact term run on the threads; the
// other terms, the wall bodies, the fluid and the films stay serial.
#include <memory>
#include <vector>

#include "engine/contact_luding.hpp"
#include "engine/fluid_coupling.hpp"
#include "engine/lubrication.hpp"
#include "engine/force_term.hpp"
#include "engine/threads.hpp"

namespace densus {

struct Scene;

/// The ordered list of enabled force terms, the optional fluid, and what they reported at the
/// last evaluation (the energy ledger above).
struct StepPipeline {
  std::vector<std::unique_ptr<ForceTerm>> terms;
  std::vector<double> power;  ///< power dissipated by each term at the last evaluation
  /// Power fed by the walls: -(F_wall . V_wall) - P L_x v_y, plus with a fluid its wall work
  /// L_x (tau_top V_top - tau_bottom V_bottom).
  double injected_power = 0.0;
  /// Drag + Archimedes and the fluid profile; null when dry (then it costs nothing).
  std::unique_ptr<FluidCoupling> fluid;
  double drag_power = 0.0;   ///< "drag+archimedes", Gamma_d+A over the last step (0 when dry)
  double fluid_power = 0.0;  ///< "fluid", Gamma_fluid of the profile in use (0 when dry)
  /// Lubrication films, applied after the second half kick (step 8); null when off.
  std::unique_ptr<Lubrication> lubrication;
  double lubrication_power = 0.0;  ///< "lubrication", Gamma_lubr over the last step

  /// Adds a term; a contact term gets the pipeline's threads.
  void add(std::unique_ptr<ForceTerm> term);
  /// The step's threads (and those of its contact terms).
  const Threads& threads() const { return threads_; }
  void set_threads(const Threads& t);
  template <class T>
  T* find() const {
    for (auto& t : terms)
      if (auto* p = dynamic_cast<T*>(t.get())) return p;
    return nullptr;
  }

 private:
  Threads threads_;
};

/// Smallest binary contact time (closed form, pair of diameter d_min); for an overdamped
/// pair, the undamped half-period pi sqrt(m12/kn).
double smallest_contact_time(const LudingParams& c, double d_min);
/// dt = fraction x smallest_contact_time.
double contact_limited_dt(const LudingParams& c, double d_min, double fraction);

/// Clears the forces, runs every term, sums the forces on the walls and the injected power.
void compute_forces(Scene& s, StepPipeline& pipeline);
/// Advances the scene by one step of s.dt (the order above).
void advance(Scene& s, StepPipeline& pipeline);

}  // namespace densus
