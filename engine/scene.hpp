#pragma once
// Everything that evolves in time, as plain data: grains, walls, box, neighbour list with the
// contact history, and the force accumulator. Behaviour lives in free functions and terms.
#include <cstdint>
#include <vector>

#include "engine/box.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/particles.hpp"
#include "engine/walls.hpp"

namespace densus {

/// Scratch of the integrator: bulk velocities at the half step (see advance()).
struct HalfStep {
  std::vector<double> vx, vy, omega;
  double top_vy = 0.0;
};

struct Scene {
  Box box;
  Particles particles;
  Forces forces;
  Walls walls;
  NeighbourList neighbours;
  HalfStep half_step;
  double dt = 0.0;
  double time = 0.0;
  std::int64_t step = 0;
  double strain = 0.0;  ///< accumulated imposed strain, integral of gamma_dot dt
};

/// Kinetic energy of the bulk grains (translation + rotation).
double kinetic_energy(const Scene& s);
/// Number of bulk grains.
std::size_t bulk_count(const Scene& s);

}  // namespace densus
