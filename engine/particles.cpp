#include "engine/particles.hpp"

#include <algorithm>

#include "engine/units.hpp"

namespace densus {

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &vx, &vy, &omega, &radius, &mass, &inv_mass, &inv_inertia})
    v->resize(n, 0.0);
  kind.resize(n, Kind::bulk);
}

std::size_t Particles::add(double x0, double y0, double d, Kind k) {
  const std::size_t i = size();
  resize(i + 1);
  x[i] = x0;
  y[i] = y0;
  radius[i] = 0.5 * d;
  mass[i] = pi * d * d / 4.0;
  inv_mass[i] = 1.0 / mass[i];
  inv_inertia[i] = 8.0 / (mass[i] * d * d);
  kind[i] = k;
  return i;
}

void Particles::permute_bulk(const std::vector<std::uint32_t>& order) {
  for (auto* v : {&x, &y, &vx, &vy, &omega, &radius, &mass, &inv_mass, &inv_inertia})
    permute_range(*v, bulk_begin, order);
  permute_range(kind, bulk_begin, order);
}

void Forces::permute_bulk(std::size_t begin, const std::vector<std::uint32_t>& order) {
  for (auto* v : {&fx, &fy, &torque}) permute_range(*v, begin, order);
}

void Forces::clear() {
  std::fill(fx.begin(), fx.end(), 0.0);
  std::fill(fy.begin(), fy.end(), 0.0);
  std::fill(torque.begin(), torque.end(), 0.0);
}

}  // namespace densus
