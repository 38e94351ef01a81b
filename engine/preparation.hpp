#pragma once
// Preparation of a shear cell (PRL "Numerical model"): random loose placement between two
// rough walls, compression under the imposed pressure to a jammed packing, then the start of
// shear with the affine velocity profile. Everything follows from the seed.
#include <cstdint>
#include <functional>

#include "engine/integrator.hpp"
#include "engine/rng.hpp"
#include "engine/scene.hpp"

namespace densus {

struct CellParams {
  std::size_t n_grains = 1000;  ///< bulk grains
  double d_min = 0.5, d_max = 1.5;  ///< diameters uniform in [d_min, d_max] (+-50 %)
  double aspect = 1.0;  ///< expected gap / period L_x, at volume fraction 0.8
  double wall_mass_factor = 1.0;  ///< top wall mass / mass of its grains
  double skin = 0.15;   ///< neighbour-list skin [d]
  std::uint64_t seed = 1;
};

struct CompressParams {
  double damping_rate = 0.1;  ///< preparation-only velocity damping [sqrt(P/rho)/d]
  double ke_per_grain = 1e-7;  ///< jammed when kinetic energy per grain is below this [P d^2]
  double load_tolerance = 1e-3;  ///< ... and |F_wall - P L_x| / (P L_x) below this
  double max_time = 500.0;       ///< give up (exception) after this time [d sqrt(rho/P)]
};

/// Grains placed on a loose lattice between the walls; no force evaluated yet.
Scene make_shear_cell(const CellParams& params);
/// Compresses under walls.pressure with no shear until jammed; returns the time it took.
double compress_to_jammed(Scene& s, StepPipeline& pipeline, const CompressParams& params);
/// Imposes the shear rate and sets every bulk grain on the affine profile.
void start_shear(Scene& s, StepPipeline& pipeline, double shear_rate);
/// Shears from s.strain to the strain `end` with the drag's vertical slip taken against the
/// cell's affine dilation (FluidCoupling::set_follow_dilation), so that the gap reaches its
/// steady value at the grains' own rate rather than the Darcy rate of the paper's fluid; then
/// restores the paper's drag. Does nothing when dry. `poll`, if given, is called every 1000
/// steps with the strain done since `start` (where the phase began: a resumed phase continues
/// from a checkpoint); false abandons the phase (returns false, the scene is then
/// mid-preparation). Returns true when complete.
bool relax_dilation(Scene& s, StepPipeline& pipeline, double start, double end,
                    const std::function<bool(double)>& poll = {});

}  // namespace densus
