#pragma once
// Fig. 1 of PRL 109, 118305: the fraction of the dissipated power due to drag plus
// Archimedes, lubrication and the fluid, at fixed phi, fitted to
//   Gamma_i / Gamma_total = c_i J / (J + alpha I^2) = c_i / (1 + alpha St),   St = I^2/J,
// weighted by the fractions' measured standard errors.
//
// alpha: by default held at the global fit's value (the paper's figure fits only the c_i);
// it can be freed, which gives an independent estimate of alpha from the dissipation
// alone (a cross-check of the single rheology). The fixed alpha's own uncertainty is not
// propagated into c_i.
#include <span>
#include <string>

#include "analysis/nlls.hpp"

namespace densus::analysis {

struct DissipationFractionFit {
  std::string name;  ///< the fraction's column name, e.g. Gamma_dA
  double c = 0.0, c_err = 0.0;
  double alpha = 0.0, alpha_err = 0.0;  ///< alpha_err = 0 when held fixed
  bool alpha_free = false;
  NllsResult fit;  ///< parameters c [, alpha]
};

/// J / (J + alpha I^2), the viscous share of K.
inline double viscous_share(double alpha, double I, double J) { return J / (J + alpha * I * I); }

/// Fits one fraction. With alpha free, the starting alpha comes from a scan over the data's
/// inverse Stokes numbers (widened by two decades), with c by weighted regression through the
/// origin at each alpha. Throws FitError on bad input, too few points or no convergence.
DissipationFractionFit fit_dissipation_fraction(const std::string& name, std::span<const double> I,
                                                std::span<const double> J,
                                                std::span<const double> fraction,
                                                std::span<const double> fraction_err, double alpha,
                                                bool alpha_free, const NllsOptions& options = {});

}  // namespace densus::analysis
