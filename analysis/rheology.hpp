#pragma once
// The constitutive laws of PRL 109, 118305 (2012) in closed form. No constant of the paper
// lives here: the six constants are always fitted from data (global_fit.hpp).
#include <string>
#include <vector>

namespace densus::analysis {

/// The six constants of the single rheology (Eqs. 6-7 with K = J + alpha I^2).
struct RheologyConstants {
  double alpha = 0.0;    ///< weight of the inertial (Bagnold) stress in K
  double phi_c = 0.0;    ///< jamming volume fraction
  double b = 0.0;        ///< slope of phi against sqrt(K)
  double mu_c = 0.0;     ///< friction coefficient at jamming (K -> 0)
  double mu_F = 0.0;     ///< friction coefficient as K -> infinity
  double sqrt_K0 = 0.0;  ///< crossover of mu(K), sqrt(K0)
};

/// Row names of the six constants in every results table, in this order.
const std::vector<std::string>& rheology_constant_names();

/// K = J + alpha I^2 (the text before Eq. 6; from Eqs. 4-5 divided by P).
inline double K_number(double alpha, double I, double J) { return J + alpha * I * I; }

/// phi(K) = phi_c - b sqrt(K), Eq. 6.
double phi_of_K(const RheologyConstants& c, double K);

/// mu(K) = mu_c + (mu_F - mu_c) / (1 + sqrt(K0/K)), Eq. 7.
double mu_of_K(const RheologyConstants& c, double K);

/// mu(phi) = mu_c + (mu_F - mu_c) / (1 + sqrt(K0 b^2 / (phi_c - phi)^2)), Eq. 8, i.e.
/// Eq. 7 at the K that Eq. 6 gives for phi. For phi >= phi_c (no K > 0 gives such a phi)
/// it is continued by its limit mu_c.
double mu_of_phi(double phi_c, double mu_c, double mu_F, double b_sqrt_K0, double phi);
/// Eq. 8 written as mu_c + (mu_F - mu_c) (phi_c - phi) / (phi_c - phi + b sqrt(K0)), which
/// is the same for phi < phi_c and continues analytically (smoothly) a little above phi_c,
/// down to phi_c + b sqrt(K0)/2 (held constant beyond). This is the form the direct fit uses:
/// noise pushes measured phi slightly above phi_c, and the kink of the physical continuation
/// at phi_c would make the finite-difference Jacobian wrong for points there.
double mu_of_phi_smooth(double phi_c, double mu_c, double mu_F, double b_sqrt_K0, double phi);
double mu_of_phi(const RheologyConstants& c, double phi);

/// K(phi) = ((phi_c - phi)/b)^2, the inverse of Eq. 6 (0 for phi >= phi_c).
double K_of_phi(const RheologyConstants& c, double phi);

}  // namespace densus::analysis
