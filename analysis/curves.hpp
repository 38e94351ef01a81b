#pragma once
// Tables of fitted curves and of the data in the fitted K, for figures/ (which read only
// what analysis/ writes). All TSV (table.hpp).
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/dissipation_fit.hpp"
#include "analysis/divergence_fit.hpp"
#include "analysis/flow_points.hpp"
#include "analysis/global_fit.hpp"
#include "analysis/mu_of_phi_fit.hpp"

namespace densus::analysis {

/// Fig. 3a,b: columns K, phi_fit (Eq. 6), mu_fit (Eq. 7) on n log-spaced K in [K_lo, K_hi].
void write_curves_K(const std::string& path, const std::vector<std::string>& comments,
                    const RheologyConstants& c, double K_lo, double K_hi, std::size_t n);

/// Figs. 2 and 3c: columns phi, mu_eq8 (derived from Eqs. 6-7), mu_eq8_direct (direct fit),
/// f_tau, f_p (fitted power laws), f_tau_eq67 = mu(K(phi))/K(phi), f_p_eq67 = 1/K(phi)
/// (Eqs. 6-7). phi runs from phi_lo to phi_c with phi_c - phi log-spaced (the divergence is
/// resolved), n values, the closest at (phi_c - phi_lo) * 1e-3 from phi_c.
void write_curves_phi(const std::string& path, const std::vector<std::string>& comments,
                      const RheologyConstants& c, const MuOfPhiFit& direct,
                      const DivergenceFit& f_tau, const DivergenceFit& f_p, double phi_lo,
                      std::size_t n);

/// The points in the fitted K: I_over_J I J K phi phi_err mu mu_err f_tau f_tau_err f_p
/// r_phi r_mu (r = normalised residual (model - data)/err of the global fit).
void write_points_K(const std::string& path, const std::vector<std::string>& comments,
                    const FlowPoints& points, const MasterCurveFit& global);

/// Fig. 1: columns St (Stokes number I^2/J, n log-spaced values in [St_lo, St_hi]),
/// I_over_J (the I/J at which a point of that St has K = K_star, i.e. the figure's fixed
/// phi: I/J = sqrt(St (1 + alpha St) / K_star)), then one column per fit, c/(1 + alpha St).
void write_curves_dissipation(const std::string& path, const std::vector<std::string>& comments,
                              const std::vector<DissipationFractionFit>& fits, double alpha,
                              double K_star, double St_lo, double St_hi, std::size_t n);

}  // namespace densus::analysis
