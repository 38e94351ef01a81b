#include "engine/walls.hpp"

#include <cmath>

#include "engine/threads.hpp"

namespace densus {

void Walls::impose_shear_velocity() {
  const double v = shear_rate * gap();
  bottom.vx = -0.5 * v;
  top.vx = 0.5 * v;
}

void Walls::place_grains(Particles& p, const Box& box, int threads) const {
  for (const WallBody* w : {&bottom, &top}) {
    // The body's shift grows without bound (V t); fold it into [0, L_x) first so that
    // offset + shift stays in [0, 2 L_x), where fold_x is exact.
    const double shift = w->x - box.lx * std::floor(w->x / box.lx);
    const std::size_t n = w->grains.size();
    // Threads write disjoint grains: the same result with any count.
    for_chunks(n, threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        const std::uint32_t i = w->grains[k];
        p.x[i] = box.fold_x(w->x_offset[k] + shift);
        p.y[i] = w->y_offset[k] + w->y;
        p.vx[i] = w->vx;
        p.vy[i] = w->vy;
        p.omega[i] = 0.0;
      }
    });
  }
}

void Walls::collect_forces(const Forces& f) {
  for (WallBody* w : {&bottom, &top}) {
    w->fx = 0.0;
    w->fy = 0.0;
    for (std::uint32_t i : w->grains) {
      w->fx += f.fx[i];
      w->fy += f.fy[i];
    }
  }
}

WallBody make_wall(const Particles& p, std::vector<std::uint32_t> grains, double y,
                   double mass_factor) {
  WallBody w;
  w.y = y;
  for (std::uint32_t i : grains) {
    w.x_offset.push_back(p.x[i]);
    w.y_offset.push_back(p.y[i] - y);
    w.mass += p.mass[i];
  }
  w.mass *= mass_factor;
  w.grains = std::move(grains);
  return w;
}

}  // namespace densus
