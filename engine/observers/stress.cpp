#include "engine/observers/stress.hpp"

#include <algorithm>
#include <cmath>

#include "engine/observers/band_geometry.hpp"
#include "engine/scene.hpp"

namespace densus {

namespace {
/// r_ij and f_ij of pair k: the unweighted virial, and the centres' heights.
struct PairVirial {
  StressTensor v;
  double yi, yj;
};

PairVirial pair_virial(const Scene& s, const PairForces& pairs, std::size_t k) {
  const Particles& p = s.particles;
  const std::uint32_t i = pairs.i[k], j = pairs.j[k];
  const double rx = s.box.wrap_dx(p.x[i] - p.x[j]), ry = p.y[i] - p.y[j];
  const double fx = pairs.fx[k], fy = pairs.fy[k];
  return {{fx * rx, fx * ry, fy * rx, fy * ry}, p.y[i], p.y[j]};
}
}  // namespace

StressTensor pair_virial_in_strip(const Scene& s, const PairForces& pairs, double y0,
                                  double y1) {
  StressTensor sum;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    PairVirial pv = pair_virial(s, pairs, k);
    const double share = segment_share_in_strip(pv.yi, pv.yj, y0, y1);
    if (share == 0.0) continue;
    pv.v *= share;
    sum += pv.v;
  }
  return sum;
}

void add_pair_virial_in_bins(const Scene& s, const PairForces& pairs, double y_lo, double w,
                             std::span<StressTensor> bins) {
  const auto n = static_cast<long>(bins.size());
  if (n == 0 || !(w > 0.0)) return;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const PairVirial pv = pair_virial(s, pairs, k);
    const double lo = std::min(pv.yi, pv.yj), hi = std::max(pv.yi, pv.yj);
    // Only the few bins the segment crosses (a pair spans at most ~1.5 d).
    const long b0 = std::max(0L, static_cast<long>(std::floor((lo - y_lo) / w)));
    const long b1 = std::min(n - 1, static_cast<long>(std::floor((hi - y_lo) / w)));
    if (hi == lo) {  // horizontal: wholly in the bin of its height (no edge round-off)
      if (b0 == b1) bins[b0] += pv.v;
      continue;
    }
    for (long b = b0; b <= b1; ++b) {
      const double share = segment_share_in_strip(pv.yi, pv.yj, y_lo + b * w, y_lo + (b + 1) * w);
      if (share == 0.0) continue;
      StressTensor part = pv.v;
      part *= share;
      bins[b] += part;
    }
  }
}

}  // namespace densus
