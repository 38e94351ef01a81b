#pragma once
// mu(phi), Eq. 8 of PRL 109, 118305, for Fig. 2. Two routes:
//  - derived: mu_of_phi(constants, phi) (rheology.hpp) from the global fit of Eqs. 6-7;
//  - direct (this file): Eq. 8 fitted to the (phi, mu) points themselves.
// Agreement of the two is a consistency check of the single rheology.
//
// Identifiability. Eq. 8 is a homographic function of phi,
//   mu = mu_F - (mu_F - mu_c) b sqrt(K0) / (phi_c + b sqrt(K0) - phi),
// so (phi, mu) data determine only three combinations of its four constants (mu_F,
// phi_c + b sqrt(K0) and (mu_F - mu_c) b sqrt(K0)); phi_c and mu_c cannot both be fitted.
// The direct fit therefore holds phi_c at the global fit's value (the critical value drawn as
// the dashed lines of Fig. 2) and fits mu_c, mu_F and b_sqrt_K0 = b sqrt(K0).
//
// Both phi and mu carry errors, so the fit uses the effective variance
//   sigma_k^2 = mu_err_k^2 + (dmu/dphi)^2 phi_err_k^2,
// with the slope of Eq. 8 taken from the previous pass; three passes (the first with the
// starting constants). Near phi_c the slope is large and the phi error dominates.
// The model is Eq. 8 in the smooth form mu_of_phi_smooth (rheology.hpp), which also describes
// points that noise has pushed slightly above phi_c.
#include "analysis/flow_points.hpp"
#include "analysis/nlls.hpp"
#include "analysis/rheology.hpp"

namespace densus::analysis {

struct MuOfPhiFit {
  double phi_c = 0.0;  ///< held fixed (from the global fit)
  double mu_c = 0.0, mu_F = 0.0, b_sqrt_K0 = 0.0;
  NllsResult fit;  ///< parameters mu_c, mu_F, b_sqrt_K0 (final pass)
};

/// Direct fit of Eq. 8 at phi_c = global.phi_c; `global` (the global fit, itself from the
/// data) also gives the starting values. Throws FitError on too few points (< 4) or no
/// convergence.
MuOfPhiFit fit_mu_of_phi(const FlowPoints& points, const RheologyConstants& global,
                         const NllsOptions& options = {});

}  // namespace densus::analysis
