#pragma once
// Observables of the central band of the shear cell (issue 4 "Observables"), and profiles
// across the whole gap. One call of sample() adds one instantaneous sample to every series;
// the run protocol decides the cadence and feeds the series to block_average().
//
// The band: the heights y with y_b + margin <= y < y_t - margin, y_b and y_t being the centre
// lines of the two walls' grains; h_b = H - 2 margin. Default margin 5 d: next to a rough wall
// the packing is layered and slips (PHYSICS-NOTES), and both effects die out within a few
// diameters; 5 d keeps them out while leaving h_b ~ 25 d of the ~35 d gap of 10^3 grains
// at I = 0.1.
// A band thinner than 2 d is refused (std::runtime_error at sample time, naming H and margin).
// A margin below ~1 d lets the band reach the wall grains; they then count for phi and the
// pair stress, never for velocities, contacts per grain or the kinetic stress (bulk only).
//
// Definitions (units of units.hpp: rho = P = d = 1; d is the mean diameter, 1):
//   stress       sigma from stress.hpp on the band: kinetic part (bulk grains whose centre is
//                in the band) + contact part (pair share of each touching pair's centre-to-
//                centre segment inside the band) + any extra pair term passed to sample(),
//                all over L_x h_b. P^p = sigma_yy (the confining stress; not the mean
//                pressure, see PHYSICS-NOTES), tau^p = -sigma_xy (> 0 when the top wall moves
//                along +x), mu = tau^p / P^p.
//   kinetic ref. v' = v - u(y): u_x(y) is the band's fitted line (below) at the grain's
//                height, u_y the band's mass-weighted mean v_y. The fit removes the mean shear
//                flow, so the kinetic part is the stress of the fluctuations only.
//   shear_rate   slope of the mass-weighted least-squares line v_x(y) over the bulk grains
//                whose centre is in the band. Mass weights: the fitted line is then the
//                velocity of the momentum (the one in the momentum balance), and the same
//                weights centre the kinetic stress (sum m v' = 0 in the band).
//   phi          sum over all grains of the exact disk area inside the band (circle-strip
//                intersection, band_geometry.hpp) over L_x h_b.
//   I = gamma_dot d sqrt(rho / P^p), J = eta_f gamma_dot / P^p, K = J + alpha I^2,
//   St = I^2/J = rho gamma_dot d^2 / eta_f (computed in this form, so gamma_dot = 0 is fine).
//                Signed with gamma_dot. Dry runs (viscosity = 0): J = 0 and the series
//                stokes_number is absent (no NaN or sentinel is ever written).
//                P^p <= 0 has no I: sample() throws std::runtime_error (a broken state).
//   contacts_per_grain  contacts counted at both ends, summed over the bulk grains whose
//                centre is in the band, over their number (rattlers included).
//   sliding_fraction    sliding / touching among the contacts whose contact point is in the
//                band (0 if there is none).
//
// Profiles: n bins of equal height across the gap in the reduced coordinate
// xi = (y - y_b) / H in [0, 1) (so bins follow the gap as it dilates). n = n_profile_bins,
// or with 0 the nearest integer to H / d at the first sample (one bin per diameter); n is then
// fixed. Per bin and per sample:
//   phi      exact area of all grains (walls' included) inside the bin / (L_x H / n);
//   u_p      mass-weighted mean v_x of the bulk grains whose centre is in the bin;
//   sigma_*  contact + extra pair parts (segment shares in the bin) + kinetic part relative to
//            the bin's own mass-weighted mean velocity, over L_x H / n.
// Profiles are kept as sums over blocks of `profile_block` consecutive samples, so that the
// mean can skip the transient (profiles(first_sample)). u_p's mean is the ratio of the summed
// momentum to the summed mass (empty bins in some samples weigh nothing); the other fields
// are plain means over samples.
//
// Ratios: mu, I, J, K are formed sample by sample. Their means differ from the ratio of the
// means (tau/P, gamma_dot/sqrt(P)) at second order in the fluctuations of P^p: in a dry run
// of 10^3 grains at I = 0.1 (10 strains, margin 5), mean(mu) = 0.408 but
// mean(tau)/mean(P) = 0.401, and mean(I) = 0.097 but mean(gamma_dot)/sqrt(mean(P)) = 0.089
// (gamma_dot and P^p fluctuate against each other), far beyond the paper's error bars. The
// series pressure, shear_stress and shear_rate are there to form ratios of means instead.
#include <cstddef>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/observers/pair_forces.hpp"
#include "engine/observers/stress.hpp"

namespace densus {

struct Scene;
class ContactForces;
class FluidProfile;

struct BandParams {
  double margin = 5.0;      ///< band edge distance from each wall's grain centre line [d]
  double alpha = 0.0;       ///< K = J + alpha I^2; used only to form K [1]
  double viscosity = 0.0;   ///< eta_f, for J and St; 0 = dry [sqrt(rho P) d]
  int n_profile_bins = 0;   ///< profile bins across the gap; 0 = nearest integer to H / d
  int profile_block = 64;   ///< samples per block of profile sums
};

/// An extra pairwise force term (e.g. lubrication) whose pair forces add to the stress.
struct NamedPairForces {
  std::string_view name;  ///< series pressure_<name> and shear_stress_<name>
  const PairForces* pairs;
};

/// Sums of every profile field over one block of consecutive samples.
struct ProfileBlock {
  std::size_t first_sample = 0, samples = 0;
  double gap = 0.0;  ///< sum of H over the samples
  std::vector<double> phi, mass, momentum, sigma_xx, sigma_xy, sigma_yy;
};

class BandObserver {
 public:
  explicit BandObserver(const BandParams& params = {});

  /// One sample: the contact pairs of the last evaluation (contacts must record its pairs,
  /// ContactForces::set_record_pairs).
  void sample(const Scene& s, const ContactForces& contacts);
  /// One sample from recorded contact pairs, plus extra pair terms (the lubrication hook).
  void sample(const Scene& s, const PairForces& contacts,
              std::span<const NamedPairForces> extra = {});

  /// With a fluid, after sample(): the fluid's own shear stress over the band,
  /// eta_f (u_f(y1) - u_f(y0)) / h_b (PRL: Gamma_fluid = eta_f gamma_dot^2), series
  /// fluid_shear_stress.
  void sample_fluid(const Scene& s, const FluidProfile& profile);

  const BandParams& params() const { return params_; }
  /// Samples taken so far.
  std::size_t size() const;

  /// Units and meaning of every series name (fixed names; see doc() for pressure_<term>).
  static const std::map<std::string, std::string>& docs();
  /// Doc of any series name, including pressure_<term> / shear_stress_<term> of extra terms.
  static std::string doc(const std::string& name);
  /// Units and meaning of the profile fields returned by profiles().
  static const std::map<std::string, std::string>& profile_docs();

  /// Profiles averaged over the blocks that start at or after `first_sample` (a block
  /// straddling it is dropped): xi, y, phi, u_p, sigma_xx, sigma_xy, sigma_yy, each of n
  /// bins; plus "samples" (one value). Empty map before the first sample.
  std::map<std::string, std::vector<double>> profiles(std::size_t first_sample = 0) const;

  // Plain state, public so that a checkpoint can save and restore it as is.
  std::map<std::string, std::vector<double>> series;  ///< one value per sample
  std::vector<ProfileBlock> profile_blocks;
  int n_bins = 0;  ///< fixed at the first sample

 private:
  void sample_profiles(const Scene& s, const PairForces& contacts,
                       std::span<const NamedPairForces> extra);

  BandParams params_;
  // Scratch for the fit, kept to avoid reallocation.
  std::vector<double> fit_y_, fit_v_, fit_w_;
  std::vector<StressTensor> bin_stress_;
};

}  // namespace densus
