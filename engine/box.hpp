#pragma once
// The simulation box: periodic along x with period lx; bounded along y by the two walls.
// The helpers assume coordinates already folded into [0, lx), so that |dx| < lx: one compare
// replaces a rounding call in the hot loops.

namespace densus {

struct Box {
  double lx = 0.0;  ///< period along x

  /// Minimum-image separation along x, for |dx| < lx.
  double wrap_dx(double dx) const {
    const double half = 0.5 * lx;
    return dx > half ? dx - lx : (dx < -half ? dx + lx : dx);
  }
  /// Folds a coordinate into [0, lx), for x in [-lx, 2 lx).
  double fold_x(double x) const { return x >= lx ? x - lx : (x < 0.0 ? x + lx : x); }
};

}  // namespace densus
