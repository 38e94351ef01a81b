#pragma once
// The particle state: plain structure of arrays. Bulk grains and the glued grains of both
// walls live in the same arrays so that one contact law serves every pair; `kind` tells them
// apart. Wall grains never integrate on their own: the wall bodies (walls.hpp) move them.
#include <cstdint>
#include <vector>

namespace densus {

enum class Kind : std::uint8_t { bulk = 0, bottom_wall = 1, top_wall = 2 };

struct Particles {
  std::vector<double> x, y;      ///< centre position
  std::vector<double> vx, vy;    ///< velocity
  std::vector<double> omega;     ///< angular velocity (z)
  std::vector<double> radius;    ///< d_i / 2
  std::vector<double> mass;      ///< rho pi d_i^2 / 4
  std::vector<double> inv_mass;  ///< 1 / mass
  std::vector<double> inv_inertia;  ///< 1 / (m d^2 / 8)
  std::vector<Kind> kind;
  /// Bulk grains occupy [bulk_begin, bulk_end): the bottom wall's grains come first, then
  /// the bulk, then the top wall's (make_shear_cell keeps this order).
  std::size_t bulk_begin = 0, bulk_end = 0;

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  /// Appends a grain of diameter d at rest; sets mass and inertia of a disk of density 1.
  std::size_t add(double x0, double y0, double d, Kind k);
  bool is_bulk(std::size_t i) const { return kind[i] == Kind::bulk; }
  /// Renumbers the bulk grains: the new grain bulk_begin + k is the old grain order[k], for
  /// `order` a permutation of [bulk_begin, bulk_end). Wall grains keep their indices, so the
  /// layout (bottom wall, bulk, top wall) and the walls' grain lists stay valid.
  void permute_bulk(const std::vector<std::uint32_t>& order);
};

/// v[begin + k] = (old) v[order[k]] for every k: the renumbering of permute_bulk on one array.
template <class T>
void permute_range(std::vector<T>& v, std::size_t begin, const std::vector<std::uint32_t>& order) {
  std::vector<T> old(v.begin() + begin, v.begin() + begin + order.size());
  for (std::size_t k = 0; k < order.size(); ++k) v[begin + k] = old[order[k] - begin];
}

/// The force accumulator, zeroed every step and kept apart from the state (what a term adds
/// is not what a particle is).
struct Forces {
  std::vector<double> fx, fy, torque;
  void resize(std::size_t n) { fx.assign(n, 0.0); fy.assign(n, 0.0); torque.assign(n, 0.0); }
  void clear();
  /// The renumbering of Particles::permute_bulk (same `order`, bulk range from `begin`).
  void permute_bulk(std::size_t begin, const std::vector<std::uint32_t>& order);
};

}  // namespace densus
