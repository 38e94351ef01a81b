#pragma once
// The parameters of one run (one campaign point), declared once in a table that serves to
// parse, validate, record in the result file and document them. Units: rho = P = d = 1
// (engine/units.hpp). A point is given by the paper's control numbers I/J and I; the
// fluid viscosity and the shear rate follow (control_numbers()).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace densus {

struct RunParams {
  // The point, in the paper's numbers.
  double I_over_J = 0.0;        ///< sqrt(rho P) d / eta_f; 0 means dry (eta_f = 0)
  double inertial_number = 0.1;  ///< I = gamma_dot d sqrt(rho/P)
  // The cell.
  std::int64_t n_grains = 1000;
  double aspect = 1.0;
  double wall_mass_factor = 1.0;
  double skin = 0.15;
  std::int64_t seed = 1;
  // The contacts.
  double kn = 1.0e4;
  double restitution = 0.9;
  double mu_p = 0.4;
  double dt_fraction = 0.02;
  // The fluid.
  std::int64_t profile_every = 1;   ///< semi-implicit solve every step (fluid_profile.hpp)
  std::int64_t profile_memory = 1;
  std::int64_t n_slabs = 0;
  std::int64_t stokes_size_factor = 0;
  std::int64_t archimedes = 1;  ///< 0: drag alone, without f_archi = phi/(1 - phi) f_drag
  double archimedes_phi = 0.0;  ///< phi of that factor; 0 = the local phi(y) (DragParams)
  std::int64_t archimedes_sphere_volume = 0;  ///< 1: that local phi as spheres' (DragParams)
  double fluid_viscosity_factor = 1.0;  ///< the profile's viscosity / the drag's eta_f (paper: 1)
  std::int64_t lubrication = 0;      ///< 1: lubrication films between grains (PRL Eqs. 2-3)
  double lubrication_delta = 0.05;   ///< regularisation length delta [d]
  // The measurements.
  double alpha = 1.0;        ///< used only to form K = J + alpha I^2 (set by the campaign)
  double band_margin = 5.0;  ///< central band: this far from each wall's grain line [d]
  // The protocol.
  double dilation_strain = 0.5;  ///< sheared first, fluid following the dilation (no samples)
  double strain = 2.0;  ///< strain cap after the start of shear
  double sample_strain = 0.01;
  double target_mu_err = 0.0;   ///< stop when stderr(mu) <= this (and phi's); 0 = run to cap
  double target_phi_err = 0.0;  ///< stop when stderr(phi) <= this (and mu's)
  double check_strain = 1.0;    ///< strain between two evaluations of the stop rule
  double checkpoint_seconds = 60.0;  ///< wall-clock time between two checkpoints
  std::string start_from;       ///< final state (.state.h5) of another point, or empty
  std::string output = "results/run.h5";
  // The machine.
  std::int64_t threads = 1;  ///< threads of a step of >= 16000 particles (engine/threads.hpp)
};

/// One row of the parameter table.
struct ParamInfo {
  std::string key, unit, doc;
  std::string type = "";  ///< "real", "integer" or "text" (filled by param_table())
};

/// The table: every key with its unit and meaning.
const std::vector<ParamInfo>& param_table();
/// Sets key to value (parsed from text); throws with the key and a suggestion if unknown.
void set_param(RunParams& p, const std::string& key, const std::string& value);
/// The value of key as text (for the result file).
std::string get_param(const RunParams& p, const std::string& key);
/// Checks ranges; throws std::invalid_argument naming the key.
void validate(const RunParams& p);
/// The nearest valid key (edit distance), for error messages.
std::string nearest_key(const std::string& key);
/// Levenshtein distance between two words.
std::size_t edit_distance(const std::string& a, const std::string& b);
/// True for keys that do not change the trajectory (where the result goes, how often it
/// checkpoints): a checkpoint or a result is reused whatever their values.
bool is_provenance_key(const std::string& key);

/// Physical inputs that follow from the control numbers (PHYSICS-NOTES "Units").
struct ControlNumbers {
  double viscosity;   ///< eta_f = 1 / (I/J), 0 when dry
  double shear_rate;  ///< gamma_dot = I
};
ControlNumbers control_numbers(const RunParams& p);

}  // namespace densus
