#include "engine/observers/band_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/units.hpp"

namespace densus {

double disk_area_below(double h, double r) {
  if (h <= -r) return 0.0;
  if (h >= r) return pi * r * r;
  return r * r * (0.5 * pi + std::asin(h / r)) + h * std::sqrt(r * r - h * h);
}

double disk_strip_area(double yc, double r, double y0, double y1) {
  if (!(y1 > y0)) return 0.0;
  // Whole disk inside: exact, without the cancellation of pi r^2 - 0.
  if (yc - r >= y0 && yc + r <= y1) return pi * r * r;
  return disk_area_below(y1 - yc, r) - disk_area_below(y0 - yc, r);
}

double segment_share_in_strip(double ya, double yb, double y0, double y1) {
  const double lo = std::min(ya, yb), hi = std::max(ya, yb);
  if (hi == lo) return (lo >= y0 && lo < y1) ? 1.0 : 0.0;
  const double inside = std::min(hi, y1) - std::max(lo, y0);
  return inside > 0.0 ? inside / (hi - lo) : 0.0;
}

LineFit fit_line(std::span<const double> y, std::span<const double> v,
                 std::span<const double> w) {
  if (y.size() != v.size() || y.size() != w.size())
    throw std::invalid_argument("fit_line: y, v and w must have the same length");
  LineFit f;
  double sy = 0.0, sv = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (!(w[k] >= 0.0)) throw std::invalid_argument("fit_line: weights must be >= 0");
    f.weight += w[k];
    sy += w[k] * y[k];
    sv += w[k] * v[k];
    f.points += (w[k] > 0.0);
  }
  if (!(f.weight > 0.0))
    throw std::invalid_argument("fit_line: no point carries weight");
  f.mean_y = sy / f.weight;
  f.mean_v = sv / f.weight;
  double syy = 0.0, syv = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double dy = y[k] - f.mean_y;
    syy += w[k] * dy * dy;
    syv += w[k] * dy * (v[k] - f.mean_v);
  }
  if (!(syy > 0.0))
    throw std::invalid_argument("fit_line: need at least two distinct heights with weight");
  f.slope = syv / syy;
  return f;
}

}  // namespace densus
