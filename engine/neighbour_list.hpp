#pragma once
// Verlet list built from a cell list, with the tangential-spring history of every pair.
//
// A pair (i < j) is listed when its gap is below `range + skin` (range = 0 for contacts; the
// lubrication list has the largest lubrication cutoff as range); the list stays valid until
// some grain has moved by more than skin/2 since the build (then two grains may have closed a
// gap of at most skin). Wall-grain pairs are never listed: each wall is one rigid body. The
// history xi of a listed pair survives rebuilds; it is zeroed when the contact opens.
#include <cstdint>
#include <vector>

#include "engine/box.hpp"
#include "engine/particles.hpp"

namespace densus {

class NeighbourList {
 public:
  explicit NeighbourList(double skin = 0.15, double range = 0.0) : skin_(skin), range_(range) {}

  /// Rebuilds the list and carries the tangential history of pairs that remain listed. With
  /// threads > 1, chunks of rows are built in parallel and laid end to end: the same list.
  void build(const Particles& p, const Box& box, int threads = 1);
  /// True when a grain has moved more than skin/2 since the last build (or never built). With
  /// threads > 1 the grains are scanned in that many chunks in parallel (the same answer).
  bool needs_rebuild(const Particles& p, const Box& box, int threads = 1) const;

  double skin() const { return skin_; }
  /// A new skin from the next step on: the list is rebuilt then, its springs carried over.
  void set_skin(double skin) {
    skin_ = skin;
    x_built_.clear();
    y_built_.clear();
  }
  /// Positions at the last build (for checkpoints: the rebuild schedule is part of the state).
  const std::vector<double>& x_built() const { return x_built_; }
  const std::vector<double>& y_built() const { return y_built_; }
  /// Restores a list saved by a checkpoint, exactly.
  void restore(std::vector<std::uint32_t> first_, std::vector<std::uint32_t> second_,
               std::vector<double> history_, std::vector<double> x_built,
               std::vector<double> y_built, std::size_t builds);
  std::size_t size() const { return first.size(); }
  std::size_t builds() const { return builds_; }
  /// (r_i + r_j)^2 of every pair, fixed between builds, so that the contact kernel's pass 1
  /// loads it instead of gathering two radii. Derived from p's radii on the first call after
  /// build(), restore() or renumber(), which drop it (one pass over the pairs a build).
  const double* reach_squared(const Particles& p);

  /// Spatial sorting (the caller's job, see advance()): every sort_every_builds builds, a
  /// system of at least sort_min_grains bulk grains is renumbered in cell order
  /// (spatial_order) before the build, so that the two grains of a pair are near in memory
  /// (at N = 16000, 27 % fewer L1 read misses and ~8 % less time than the preparation's
  /// row-by-row order). Shear mixes the order again only slowly: neighbours drift apart by
  /// about one cell column per unit strain, and 50 builds are ~0.2 strain. Smaller systems fit
  /// in the caches anyway: there the sort buys nothing, and they keep their numbering.
  static constexpr std::size_t sort_every_builds = 50, sort_min_grains = 4096;
  /// True when the coming build should be preceded by a spatial sort.
  bool sort_due(std::size_t bulk_grains) const {
    return bulk_grains >= sort_min_grains && builds_ % sort_every_builds == 0;
  }
  /// Follows a renumbering of the grains, new_index[old] = new: pairs (re-sorted into the
  /// list's order), their history and the build positions move with their grains.
  void renumber(const std::vector<std::uint32_t>& new_index);

  // The pairs, grouped by first index (ascending); history[k] belongs to pair k. Change the
  // pairs only through build(), restore() and renumber(): reach_squared() follows those.
  std::vector<std::uint32_t> first, second;
  std::vector<double> history;

 private:
  double skin_;
  double range_;
  std::size_t builds_ = 0;
  std::vector<double> x_built_, y_built_;
  std::vector<double> reach_squared_;
  // Scratch kept between builds to avoid reallocation.
  std::vector<std::uint32_t> cell_start_, cell_grains_, row_start_;
  /// The rows one thread builds (a cache line of its own: its vectors grow as it builds).
  struct alignas(64) ChunkRows {
    std::vector<std::uint32_t> first, second, row;
    std::vector<double> history;
  };
  std::vector<ChunkRows> chunk_rows_;
};

/// The bulk grains [bulk_begin, bulk_end) in cell order: cells of side about `cell` (equal
/// columns along the period), taken along the longer side of the box first (columns when L_x
/// exceeds the height); stable, so deterministic. The result is the `order` of
/// Particles::permute_bulk.
std::vector<std::uint32_t> spatial_order(const Particles& p, const Box& box, double cell);

/// All pairs with gap below `skin` by brute force (for tests): (i, j) with i < j.
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Particles& p,
                                                                       const Box& box,
                                                                       double reach_gap);

}  // namespace densus
