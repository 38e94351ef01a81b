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

  /// Rebuilds the list and carries the tangential history of pairs that remain listed.
  void build(const Particles& p, const Box& box);
  /// True when a grain has moved more than skin/2 since the last build (or never built).
  bool needs_rebuild(const Particles& p, const Box& box) const;

  double skin() const { return skin_; }
  /// Positions at the last build (for checkpoints: the rebuild schedule is part of the state).
  const std::vector<double>& x_built() const { return x_built_; }
  const std::vector<double>& y_built() const { return y_built_; }
  /// Restores a list saved by a checkpoint, exactly.
  void restore(std::vector<std::uint32_t> first_, std::vector<std::uint32_t> second_,
               std::vector<double> history_, std::vector<double> x_built,
               std::vector<double> y_built, std::size_t builds);
  std::size_t size() const { return first.size(); }
  std::size_t builds() const { return builds_; }

  // The pairs, grouped by first index (ascending); history[k] belongs to pair k.
  std::vector<std::uint32_t> first, second;
  std::vector<double> history;

 private:
  double skin_;
  double range_;
  std::size_t builds_ = 0;
  std::vector<double> x_built_, y_built_;
  // Scratch kept between builds to avoid reallocation.
  std::vector<std::uint32_t> cell_start_, cell_grains_, row_start_;
};

/// All pairs with gap below `skin` by brute force (for tests): (i, j) with i < j.
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Particles& p,
                                                                       const Box& box,
                                                                       double reach_gap);

}  // namespace densus
