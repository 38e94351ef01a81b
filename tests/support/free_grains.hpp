#pragma once
// Small scenes for unit tests: free grains in a wide periodic box, with no walls.
#include <cmath>
#include <cstddef>
#include <memory>

#include "engine/contact_forces.hpp"
#include "engine/integrator.hpp"
#include "engine/rng.hpp"
#include "engine/scene.hpp"

namespace densus::scenes {

inline Scene free_grains(double lx) {
  Scene s;
  s.box.lx = lx;
  return s;
}

/// Adds n bulk grains at random in [x0, x1) x [y0, y1), diameters in [0.5, 1.5), velocities
/// and spins uniform in [-1, 1): a cluster of overlapping grains in random motion.
inline void add_random_grains(Scene& s, Rng& rng, std::size_t n, double x0, double x1, double y0,
                              double y1) {
  for (std::size_t k = 0; k < n; ++k) {
    s.particles.add(rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(0.5, 1.5), Kind::bulk);
    s.particles.vx.back() = rng.uniform(-1, 1);
    s.particles.vy.back() = rng.uniform(-1, 1);
    s.particles.omega.back() = rng.uniform(-1, 1);
  }
}

/// The sums over every grain of the forces and of the torques about the origin (Newton's third
/// law makes them vanish), with the scale sum |fx| + |fy| to compare them with.
struct NetForce {
  double fx = 0.0, fy = 0.0, lz = 0.0, scale = 0.0;
};
inline NetForce net_force(const Scene& s) {
  NetForce n;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    n.fx += s.forces.fx[i];
    n.fy += s.forces.fy[i];
    n.lz += s.particles.x[i] * s.forces.fy[i] - s.particles.y[i] * s.forces.fx[i] +
            s.forces.torque[i];
    n.scale += std::abs(s.forces.fx[i]) + std::abs(s.forces.fy[i]);
  }
  return n;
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
