#pragma once
// The particle stress of a horizontal strip, from its kinetic and pair-force parts.
//
// Convention: compression positive (a granular packing under load has sigma_yy > 0), and
//   sigma_ab = (1 / (L_x h)) [ sum_{i in strip} m_i v'_{i,a} v'_{i,b}
//                              + sum_{pairs} s_ij f_{ij,a} r_{ij,b} ],
// with r_ij = r_i - r_j (minimum image), f_ij the force on i, and v' the velocity relative to
// the mean flow (band_observer.hpp says which). So sigma_xy is the x-momentum flux across
// planes of normal y: the traction the walls balance (tau = -sigma_xy > 0 when the top wall
// moves along +x), and sigma_yy is the confining stress P^p.
//
// Pair share s_ij (why not "the contact point lies in the strip"): the force of a pair acts
// along the segment joining the two centres (the contact point is on it), and s_ij is the share
// of that segment inside the strip (segment_share_in_strip). This is the Irving-Kirkwood
// volume average of the stress field over the strip with point masses at the centres, i.e. the
// mean over every horizontal plane in the strip of the force crossing that plane ("method of
// planes", Todd, Evans & Daivis, Phys. Rev. E 52, 1627 (1995)). Force balance then makes
// sigma_yy equal the wall load exactly in a static packing, however thin the strip, whereas
// the contact-point rule is only right on average (pairs straddling the edges add noise).
// The kinetic part counts grains whose centre lies in the strip (the same point masses).
#include <span>

#include "engine/observers/pair_forces.hpp"

namespace densus {

struct Scene;

/// A 2D stress (or a sum of virials before division by the area). xy and yx differ by the
/// torques of tangential forces; they agree on average in a steady state.
struct StressTensor {
  double xx = 0.0, xy = 0.0, yx = 0.0, yy = 0.0;
  StressTensor& operator+=(const StressTensor& o) {
    xx += o.xx;
    xy += o.xy;
    yx += o.yx;
    yy += o.yy;
    return *this;
  }
  StressTensor& operator*=(double a) {
    xx *= a;
    xy *= a;
    yx *= a;
    yy *= a;
    return *this;
  }
};

/// sum over pairs of s_ij f_ij,a r_ij,b for the strip y0 <= y < y1 (not yet divided by area).
StressTensor pair_virial_in_strip(const Scene& s, const PairForces& pairs, double y0, double y1);

/// The same on n = bins.size() adjacent strips [y_lo + k w, y_lo + (k+1) w), added into bins;
/// the parts of segments outside [y_lo, y_lo + n w) are dropped.
void add_pair_virial_in_bins(const Scene& s, const PairForces& pairs, double y_lo, double w,
                             std::span<StressTensor> bins);

}  // namespace densus
