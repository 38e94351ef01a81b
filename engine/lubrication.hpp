#pragma once
// Lubrication between grains separated by a thin film (PRL Eqs. 2-3, after Cox 1974):
//   f_n = -(3/8) pi eta_f d_ij (du.n) / (h + delta)
//   f_t = -(1/2) pi eta_f ln(d_ij / (2 (h + delta))) (du.t)
// with d_ij = 2 d_i d_j / (d_i + d_j), truncated for h > (d_i + d_j)/4.
//
// Choices:
// - du.t is the relative velocity of the grains' facing surfaces, rotation included
//   (u_t = (v_i - v_j).t - (r_i w_i + r_j w_j)): a film shears with the surfaces, and a
//   rolling pair shears no film. `include_rotation = false` gives the centre velocities.
// - An overlapping pair (h < 0) keeps the film law at h = 0: the film is closed, the contact
//   law takes over, and the coefficient stays finite for any delta > 0.
// - The tangential coefficient is clamped at 0 where the log turns negative (h + delta >
//   d_ij/2, possible near the cutoff under polydispersity): a film never feeds energy.
//
// Scheme and stability: the film forces are linear in the relative velocity of each pair, so
// each pair's two-body problem over a time h has the exact solution u <- u exp(-a W h) (a the
// coefficient, W the pair's inverse effective mass, rotation included), applied as equal and
// opposite impulses. Pairs are swept forward over dt/2, then backward over dt/2 (symmetric,
// second order when a W dt << 1). Every pair map is a contraction of the kinetic energy, so
// their product is too: the scheme is stable for any dt and any viscosity, and the kinetic
// energy it removes is exactly what it reports as dissipated. When a W dt >> 1 the sweep
// approaches the rigid-film limit in Gauss-Seidel fashion (accuracy, not stability, limit).
// Wall grains have infinite mass here; the impulses on the top wall's grains move the top
// wall's body, so momentum is conserved and the pressure control feels the films.
#include <map>
#include <string>
#include <vector>

#include "engine/reproducible_math.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/units.hpp"

namespace densus {

struct Scene;

struct LubricationParams {
  double viscosity = 0.0;  ///< eta_f [sqrt(rho P) d]
  double delta = 0.05;     ///< regularisation length [d]
  bool include_rotation = true;
  void validate() const;
};

class Lubrication {
 public:
  explicit Lubrication(const LubricationParams& params, double d_max = 1.5, double skin = 0.15);
  /// Applies the film impulses of one step dt to the velocities; returns the dissipated
  /// energy (>= 0).
  double relax(Scene& s, double dt);
  const LubricationParams& params() const { return params_; }
  /// Pairs and their last-step impulses (normal, tangential on the first grain), for stress.
  const NeighbourList& pairs() const { return list_; }
  const std::vector<double>& impulse_n() const { return impulse_n_; }
  const std::vector<double>& impulse_t() const { return impulse_t_; }
  /// The film list (pairs and rebuild reference) as named vectors, for a checkpoint: restored,
  /// the films are swept in the same order as in the saved run.
  std::map<std::string, std::vector<double>> state() const;
  void restore(const std::map<std::string, std::vector<double>>& state);
  /// Number of pairs inside the cutoff at the last step.
  std::size_t active_pairs() const { return films_.count; }
  /// Energy the walls fed through films in the last step along their imposed x-velocity,
  /// -(x-impulse on wall grain) v_wall (the y-work is the top wall's own kinetic energy).
  double injected_energy() const { return injected_; }

 private:
  /// The pairs inside the cutoff at this step, by film q (structure of arrays: prepare's
  /// second pass, which holds the exp and log, vectorises): geometry and the exact decay over
  /// dt/2. dx, dy, dist, radius_i, radius_j are the first pass's, read by the second.
  struct Films {
    std::vector<std::uint32_t> k;      ///< index in list_
    std::vector<double> dx, dy, dist;  ///< r_i - r_j (minimum image) and its length
    std::vector<double> radius_i, radius_j;
    std::vector<double> nx, ny;            ///< unit vector from j to i
    std::vector<double> wi, wj;            ///< inverse masses (0 for wall grains)
    std::vector<double> spin_i, spin_j;    ///< r/I: spin change per unit tangential impulse
    std::vector<double> lever_i, lever_j;  ///< radii in the surface velocity (0 without rotation)
    std::vector<double> mass_n, mass_t;    ///< effective masses 1/W, normal and tangential
    std::vector<double> decay_n, decay_t;  ///< exp(-a W dt/2)
    std::size_t count = 0;
    void resize(std::size_t n);
  };
  void prepare(const Scene& s, double h);
  double sweep(Scene& s, bool forward);
  LubricationParams params_;
  NeighbourList list_;
  std::vector<double> impulse_n_, impulse_t_;
  Films films_;
  double injected_ = 0.0;
};

/// The film coefficients of PRL Eqs. 2-3 for a pair (a_n, a_t), 0 beyond the cutoff.
struct FilmCoefficients {
  double normal, tangential;
};
FilmCoefficients film_coefficients(const LubricationParams& p, double ri, double rj, double gap);
/// The same for a pair inside the cutoff (gap < (ri + rj)/2), without the test, so that a loop
/// over films vectorises (engine/reproducible_math.hpp's log: the same bits in every clone).
[[gnu::always_inline]] inline FilmCoefficients film_coefficients_inside(const LubricationParams& p,
                                                                        double ri, double rj,
                                                                        double gap) {
  const double dij = 4.0 * ri * rj / (ri + rj);  // 2 d_i d_j / (d_i + d_j)
  const double film = (gap > 0.0 ? gap : 0.0) + p.delta;
  const double an = 0.375 * pi * p.viscosity * dij / film;
  const double log_ratio = log_positive(dij / (2.0 * film));
  return {an, 0.5 * pi * p.viscosity * (log_ratio > 0.0 ? log_ratio : 0.0)};
}

}  // namespace densus
