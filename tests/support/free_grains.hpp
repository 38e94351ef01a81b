#pragma once
// Small scenes for unit tests: free grains in a wide periodic box, with no walls.
#include <memory>

#include "engine/contact_forces.hpp"
#include "engine/integrator.hpp"
#include "engine/scene.hpp"

namespace densus::scenes {

inline Scene free_grains(double lx) {
  Scene s;
  s.box.lx = lx;
  return s;
}

/// Call after adding the grains: marks all as bulk, sizes the forces, builds the list.
inline void finish(Scene& s, StepPipeline& pipeline) {
  s.particles.bulk_begin = 0;
  s.particles.bulk_end = s.particles.size();
  s.forces.resize(s.particles.size());
  s.neighbours.build(s.particles, s.box);
  compute_forces(s, pipeline);
}

/// Elastic frictionless contacts (e = 1, mu_p = 0): energy is conserved.
inline LudingParams elastic(double kn) {
  LudingParams c;
  c.kn = kn;
  c.kt = 0.5 * kn;
  c.beta_n = c.beta_t = 0.0;
  c.mu_p = 0.0;
  return c;
}

inline StepPipeline contacts_only(const LudingParams& c) {
  StepPipeline p;
  p.add(std::make_unique<ContactForces>(c));
  return p;
}

}  // namespace densus::scenes
