#pragma once
// One time step: velocity Verlet for the bulk grains and the top wall's y-motion.
//
//   1. half kick   v += F/m dt/2, omega += T/I dt/2, top wall v_y += a dt/2
//   2. walls       impose V = gamma_dot H on the wall x-velocities
//   3. drift       x += v dt for grains and wall bodies; wall grains follow their body
//   4. predict     v(t+dt) ~ v(t+dt/2) + F(t)/m dt/2, for the dashpots (second order)
//   5. neighbours  rebuild when a grain moved more than skin/2
//   6. forces      clear, then every enabled term in order; sum the forces on the walls
//   7. half kick   v(t+dt) = v(t+dt/2) + F(t+dt)/m dt/2
//
// Stability: velocity Verlet is stable for dt < 2/omega_0 with omega_0 = sqrt(kn/m12), i.e.
// dt < (2/pi) t_c ~ 0.64 t_c for the stiffest (smallest) pair; a dashpot beta alone needs
// dt < 2 m12/beta. The default dt = t_c/50 (contact_limited_dt) is far inside both.
#include <memory>
#include <vector>

#include "engine/contact_luding.hpp"
#include "engine/force_term.hpp"

namespace densus {

struct Scene;

/// The ordered list of enabled force terms and what they reported at the last evaluation.
struct StepPipeline {
  std::vector<std::unique_ptr<ForceTerm>> terms;
  std::vector<double> power;  ///< power dissipated by each term at the last evaluation
  double injected_power = 0.0;  ///< power fed by the walls: -(F_wall . V_wall) - P L_x v_y

  void add(std::unique_ptr<ForceTerm> term);
  template <class T>
  T* find() const {
    for (auto& t : terms)
      if (auto* p = dynamic_cast<T*>(t.get())) return p;
    return nullptr;
  }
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
