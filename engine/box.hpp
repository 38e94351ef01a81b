#pragma once
// The simulation box: periodic along x with period lx; bounded along y by the two walls.
#include <cmath>

namespace densus {

struct Box {
  double lx = 0.0;  ///< period along x

  /// Minimum-image separation along x.
  double wrap_dx(double dx) const { return dx - lx * std::nearbyint(dx / lx); }
  /// Folds a coordinate into [0, lx).
  double fold_x(double x) const {
    x -= lx * std::floor(x / lx);
    return x >= lx ? x - lx : x;
  }
};

}  // namespace densus
