#pragma once
// The two rough walls: rigid bodies made of glued grains (PRL "Numerical model").
//
// Each wall carries a layer of grains at fixed offsets from the body's reference point
// (x shift along the period, height y). The gap is H = top.y - bottom.y, between the centre
// lines of the two layers. The x-velocities are imposed, -V/2 and +V/2 with V = gamma_dot H,
// so the mean shear rate stays gamma_dot as H changes. The bottom wall is fixed in y.
//
// Pressure control, top wall: M dv_y/dt = F_y - P L_x, with F_y the force of the bulk on the
// wall grains. No extra damping: the contact dashpots damp the wall-on-packing mode, and a
// damping on v_y would make the pressure lag behind dilation (P_wall = P + zeta v_y).
// M defaults to the mass of the wall's own grains (mass_factor = 1): the mode's period
// ~ 2 pi sqrt(M H / (kn Lx)) is then a few tenths of a time unit, short against 1/gamma_dot
// for every I of the paper, so the load follows dilation without lag, and long against t_c,
// so the explicit step is stable (tests/physics/test_pressure_control.cpp shows both).
#include <cstdint>
#include <vector>

#include "engine/box.hpp"
#include "engine/particles.hpp"

namespace densus {

struct WallBody {
  std::vector<std::uint32_t> grains;  ///< indices into Particles
  std::vector<double> x_offset, y_offset;
  double x = 0.0, y = 0.0;    ///< body shift along x (unwrapped) and height
  double vx = 0.0, vy = 0.0;
  double mass = 0.0;
  double fx = 0.0, fy = 0.0;  ///< force of the bulk on the wall, summed over its grains
};

struct Walls {
  WallBody bottom, top;
  double pressure = 1.0;    ///< imposed confining pressure P
  double shear_rate = 0.0;  ///< imposed mean shear rate gamma_dot = V / H

  double gap() const { return top.y - bottom.y; }
  /// Imposed x-velocities from the current gap.
  void impose_shear_velocity();
  /// Moves and sets the velocity of every wall grain from its body (on `threads` threads: at
  /// N = 68352 this serial loop was ~8 % of a two-thread step, which the other thread waited on).
  void place_grains(Particles& p, const Box& box, int threads = 1) const;
  /// Sums the forces on each wall's grains into the bodies.
  void collect_forces(const Forces& f);
  /// Top wall y-acceleration under the imposed pressure.
  double top_acceleration(const Box& box) const {
    return top.mass > 0.0 ? (top.fy - pressure * box.lx) / top.mass : 0.0;
  }
};

/// Builds a wall body from grains already in `p` (indices), at reference height y.
WallBody make_wall(const Particles& p, std::vector<std::uint32_t> grains, double y,
                   double mass_factor);

}  // namespace densus
