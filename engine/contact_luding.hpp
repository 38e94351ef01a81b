#pragma once
// Luding's linear viscoelastic contact with Coulomb friction (PRL "Numerical model" (i);
// S. Luding, Granular Matter 10, 235 (2008)). Used for bulk-bulk and bulk-wall-grain pairs.
//
// Normal:     f_n = kn delta - beta_n v_n             (delta: overlap, v_n = (v_i - v_j).n)
// Tangential: f_t = -kt xi - beta_t v_t, |f_t| <= mu_p f_n; while sliding the spring xi is
//             truncated so that kt |xi| matches the Coulomb limit (Luding 2008, Eq. 21).
// n points from j to i and t = z x n; v_t is the relative velocity of the contact points.
// Lever arms are a_i = r_i - delta/2 and a_j = r_j - delta/2, so both grains see the force at
// the same point and angular momentum is conserved exactly (not only to O(delta)).
// beta_n is held fixed for all pairs (the paper's convention), so e varies with the pair's
// reduced mass under polydispersity; `restitution` gives e for two grains of diameter 1.
#include <cmath>

namespace densus {

struct LudingParams {
  double kn = 1.0e4;      ///< normal stiffness [P]
  double kt = 0.5e4;      ///< tangential stiffness [P] (paper: 0.5 kn)
  double beta_n = 4.20;   ///< normal damping [sqrt(P rho d^2)]
  double beta_t = 2.97;   ///< tangential damping [sqrt(P rho d^2)]
  double mu_p = 0.4;      ///< Coulomb friction coefficient between grains
};

/// Reduced mass of two disks of diameters d1, d2 and density 1.
double reduced_mass(double d1, double d2);
/// beta_n giving restitution e for reduced mass m12 (closed form, e in (0,1]).
double damping_from_restitution(double e, double kn, double m12);
/// Restitution of a head-on collision, e = exp(-eta0 t_c), eta0 = beta/(2 m12); 0 if overdamped.
double restitution(double kn, double beta_n, double m12);
/// Contact duration t_c = pi / sqrt(kn/m12 - eta0^2); infinity if overdamped.
double contact_time(double kn, double beta_n, double m12);

/// Builds the paper's parameter set from kn and a restitution e for two mean grains:
/// kt = 0.5 kn, beta_t = beta_n sqrt(kt/kn) (reproduces the SM pairs 1.33/0.94, 4.20/2.97).
LudingParams luding_from_restitution(double kn, double e, double mu_p);

/// Result of one pair evaluation.
struct ContactResult {
  double fx, fy;       ///< force on i (j receives the opposite)
  double torque_i, torque_j;
  double power_dissipated;  ///< dashpots + Coulomb sliding (spring energy change excluded)
  bool sliding;
};

/// Evaluates one touching pair (overlap > 0). `xi` is the tangential spring, updated in place
/// by xi += v_t dt (then truncated if sliding). dx, dy = r_i - r_j (minimum image), dist = |dx|.
inline ContactResult luding_contact(const LudingParams& c, double dx, double dy, double dist,
                                    double ri, double rj, double dvx, double dvy, double wi,
                                    double wj, double dt, double& xi) {
  const double inv = 1.0 / dist;
  const double nx = dx * inv, ny = dy * inv;
  const double tx = -ny, ty = nx;
  const double overlap = ri + rj - dist;
  const double ai = ri - 0.5 * overlap, aj = rj - 0.5 * overlap;
  const double vn = dvx * nx + dvy * ny;
  const double vt = dvx * tx + dvy * ty - (ai * wi + aj * wj);
  const double fn = c.kn * overlap - c.beta_n * vn;
  const double xi_old = xi;
  xi += vt * dt;
  double ft = -c.kt * xi - c.beta_t * vt;
  const double fmax = c.mu_p * (fn > 0.0 ? fn : 0.0);
  bool sliding = false;
  if (std::abs(ft) > fmax) {
    sliding = true;
    ft = std::copysign(fmax, ft);
    xi = -(ft + c.beta_t * vt) / c.kt;  // spring truncated to the Coulomb limit
  }
  // Tangential dissipation: the work -f_t v_t the grains lose minus what the spring stores.
  // Sticking, this is beta_t v_t^2 + kt v_t^2 dt/2 (the update's own O(dt) part); sliding, it
  // counts the spring's truncation, and a spring that grows or shrinks with v_t while sliding
  // (mu_p = 0 included) is not counted as dissipated.
  const double spring_gain = 0.5 * c.kt * (xi * xi - xi_old * xi_old) / dt;
  const double power = c.beta_n * vn * vn - ft * vt - spring_gain;
  return {fn * nx + ft * tx, fn * ny + ft * ty, -ai * ft, -aj * ft, power, sliding};
}

}  // namespace densus
