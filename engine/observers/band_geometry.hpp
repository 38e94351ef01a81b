#pragma once
// Geometry and fits behind the band observables (band_observer.hpp): the exact area of a disk
// inside a horizontal strip, the share of a segment inside a strip, and a weighted straight-line
// fit. Plain functions of numbers, tested on their own (tests/unit/test_band_observer.cpp).
#include <cstddef>
#include <span>

namespace densus {

/// Area of the part of a disk of radius r lying below the line at height h above its centre:
///   A(h) = r^2 (pi/2 + asin(h/r)) + h sqrt(r^2 - h^2),   h clamped to [-r, r],
/// i.e. 0 at h = -r, pi r^2 / 2 at h = 0, pi r^2 at h = r (the circular segment, integrated
/// chord 2 sqrt(r^2 - h^2)).
double disk_area_below(double h, double r);

/// Exact area of the disk (centre height yc, radius r) inside the strip y0 <= y <= y1:
/// A(y1 - yc) - A(y0 - yc). Zero for an empty strip (y1 <= y0).
double disk_strip_area(double yc, double r, double y0, double y1);

/// Share of the straight segment between heights ya and yb that lies in y0 <= y < y1: the
/// length of [min, max] inside the strip over |yb - ya|. A horizontal segment (ya == yb)
/// counts wholly in the strip that holds its height (half-open, so adjacent bins share
/// nothing twice).
double segment_share_in_strip(double ya, double yb, double y0, double y1);

/// Weighted least-squares straight line v ~ mean_v + slope (y - mean_y).
struct LineFit {
  double slope = 0.0;
  double mean_y = 0.0, mean_v = 0.0;  ///< weighted means of y and v
  double weight = 0.0;                ///< sum of the weights
  std::size_t points = 0;
  double at(double y) const { return mean_v + slope * (y - mean_y); }
};

/// Fits v(y) by weighted least squares (two passes about the weighted means, so an exactly
/// linear v is recovered to round-off). Throws std::invalid_argument if the sizes differ, a
/// weight is negative, or fewer than two distinct heights carry weight.
LineFit fit_line(std::span<const double> y, std::span<const double> v,
                 std::span<const double> w);

}  // namespace densus
