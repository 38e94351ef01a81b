#pragma once
/// The mean fluid velocity profile u_f(y) across the gap (PRL 109, 118305, Supplemental Material,
/// "Solving the two-phase hydrodynamics model").
///
/// Physics. The fluid is a steady, inertia-free Newtonian continuum averaged over x and time:
///     0 = div sigma^f - F          (SM Eq. 3),   sigma^f_xy = eta_f du/dy,
/// where F is the coupling term, the force per volume exerted BY the fluid ON the grains
/// (drag + Archimedes, SM Eq. 4: F = (1/dV) sum_k (f_drag_k + f_archi_k) = F_drag/(1 - phi)).
/// The fluid itself feels -F. Along x this reads
///     d/dy (eta_f du/dy) = <F_x>(y),
/// integrated twice (SM Eq. 7) with the constant stress tau_0 chosen so that the fluid does not
/// slip on either wall:
///     u(y) = V_bottom + (1/eta_f) int_0^y ( tau_0 + G(y') ) dy',   G(y) = int_0^y <F_x> dy''.
/// Sign check: a grain at rest in a moving fluid gets f_drag > 0 along the flow, so F_x > 0 and
/// u is convex there: the fluid is slowed towards the grain (test
/// FluidCoupling.FluidIsSlowedTowardsGrainsAtRest).
///
/// Numerics. The gap [y_bottom, y_top] (height H, which changes slowly) is cut into n_slabs equal
/// slabs; the profile lives on the n_slabs + 1 slab boundaries ("nodes") in the reduced
/// coordinate s = (y - y_bottom)/H in [0, 1], so it follows the gap when H changes. <F_x> is
/// constant in each slab (the grains' deposits averaged over the slab and over profile_every
/// steps), so G is exact at the nodes and piecewise linear, and the node recursion
///     u_{j+1} - u_j = (dy/eta_f) (tau_0 + (G_j + G_{j+1})/2)
/// is the exact double integral of that piecewise-constant forcing. For a smooth force density
/// the profile is second order in the slab width (tests measure the order).
///
/// Memory (SM: "the average of the 10^4 last fluid profiles"). Every solved profile is stored as
/// its deviation w(s) = u(s) - Couette(s) from the linear profile between the wall velocities of
/// that solve; the profile in use is the current Couette profile plus the mean of the last
/// profile_memory deviations. With fixed wall velocities (the paper's case) this is exactly the
/// running mean of the last profile_memory profiles; when a wall velocity changes, no-slip holds
/// at once instead of after profile_memory solves. The ring starts filled with zero deviations,
/// i.e. with the initial linear Couette profile, so the damping acts from the first solve: after
/// k <= M solves of an unchanged forcing the profile in use is (1 - k/M) Couette + (k/M) solution.
/// Storage: profile_memory x (n_slabs + 1) doubles (8 MB for the paper's 10^4 profiles and 100
/// slabs); the running sum is recomputed from the ring once per wrap, so it cannot drift.
#include <cstddef>
#include <vector>

namespace densus {

/// Parameters of the fluid profile solver, in the units of units.hpp (rho = P = d = 1).
struct FluidParams {
  double viscosity = 0.0;      ///< eta_f, fluid viscosity (= 1/(I/J) in these units)
  int profile_every = 200;     ///< steps of deposits averaged into one solve (SM: 200)
  int profile_memory = 10000;  ///< number of solved profiles averaged into the one in use
                               ///< (SM: 10^4); memory = profile_every x profile_memory steps
  int n_slabs = 0;             ///< number of horizontal slabs across the gap (required > 0)
  double central_band = 0.5;   ///< centred fraction of the gap used by mean_fluid_shear_stress

  /// Throws std::invalid_argument naming the first inconsistent field.
  void validate() const;
};

/// Mean fluid velocity u_f(y) across the gap, solved from the averaged coupling force.
class FluidProfile {
 public:
  /// lx: period of the box along x (the slab volume is lx x slab height). The profile starts as
  /// linear Couette between the wall velocities.
  FluidProfile(const FluidParams& params, double lx, double y_bottom, double y_top, double v_bottom,
               double v_top);

  /// Updates the walls' positions (the no-slip planes) and x-velocities; call once per step.
  void set_walls(double y_bottom, double y_top, double v_bottom, double v_top);

  /// Slab holding height y; heights outside the gap go to the nearest edge slab.
  int slab_of(double y) const;
  /// Adds the x-force exerted by the fluid on one grain at height y (its drag + Archimedes,
  /// i.e. f_drag_x/(1 - phi), best the step's mean force from the exponential kick).
  void deposit(double y, double fx_coupling) { deposit_slab(slab_of(y), fx_coupling); }
  /// Same, for a grain whose slab (in [0, n_slabs)) the caller has already found, or a per-slab
  /// partial sum (e.g. from a threaded reduction).
  void deposit_slab(int slab, double fx_coupling) { slab_force_[slab] += fx_coupling; }
  /// Ends one step of deposits; every profile_every-th call solves a new profile, pushes it
  /// into the memory and returns true.
  bool end_step();
  /// Refills the memory with zero deviations: the profile in use becomes linear Couette
  /// (e.g. when a run continues from another point). Pending deposits are dropped.
  void reset_to_couette();

  /// u_f(y): linear interpolation between nodes; the wall velocity outside the gap.
  double velocity(double y) const;
  /// du_f/dy in the slab holding y (the slab-mean shear rate of the profile in use).
  double shear_rate(double y) const;
  /// tau_f(y) = eta_f du_f/dy, slab mean, in the slab holding y.
  double fluid_shear_stress(double y) const { return viscosity_ * shear_rate(y); }
  /// Mean of tau_f over the centred band of width central_band x H:
  /// eta_f (u(s_hi) - u(s_lo)) / (H (s_hi - s_lo)).
  double mean_fluid_shear_stress() const;
  /// eta_f du/dy exactly at the bottom wall (tau_0 of SM Eq. 7), averaged like the profile.
  double wall_shear_stress_bottom() const;
  /// eta_f du/dy exactly at the top wall (tau_0 + G(H)), averaged like the profile.
  double wall_shear_stress_top() const;
  /// Power dissipated by fluid viscosity per unit length along x,
  /// Gamma_fluid = int_gap eta_f (du/dy)^2 dy = sum_slabs eta_f (du_j/dy)^2 dy (PRL Fig. 1:
  /// eta_f gamma_dot^2 per unit area). For one solved profile it closes the discrete ledger
  /// tau_top V_top - tau_bottom V_bottom = Gamma_fluid + sum_j ubar_j I_j exactly, with I_j the
  /// slab impulse int_slab <F_x> dy and ubar_j the slab-centre velocity.
  double dissipated_power() const;

  int n_slabs() const { return n_slabs_; }
  double gap() const { return y_top_ - y_bottom_; }
  double slab_width() const { return gap() / n_slabs_; }
  /// Height of node j (slab boundary), j = 0..n_slabs.
  double node_y(int j) const { return y_bottom_ + gap() * j / n_slabs_; }
  /// Number of profiles solved so far.
  long solves() const { return solves_; }

 private:
  /// Solves one profile from the pending deposits and pushes it into the memory.
  void solve_and_push();

  double viscosity_;
  int every_;
  int memory_;
  int n_slabs_;
  double central_band_;
  double lx_;
  double y_bottom_, y_top_, v_bottom_, v_top_;

  std::vector<double> slab_force_;  ///< sum of deposited forces per slab since the last solve
  int pending_steps_ = 0;           ///< steps deposited since the last solve
  long solves_ = 0;

  // Memory: ring of profile_memory records of n_slabs + 1 values each, laid out as
  // [w_1 .. w_{n-1}, tau_bottom', tau_top'], w_j the interior node deviations from Couette
  // (w_0 = w_n = 0) and tau' the wall stresses minus the Couette stress eta_f (V_t - V_b)/H.
  std::vector<double> ring_;
  std::vector<double> ring_sum_;  ///< running sum of the records in the ring
  int ring_next_ = 0;             ///< slot the next record overwrites
  std::vector<double> mean_dev_;  ///< mean deviation at the nodes 0..n (ends are zero)
  double mean_tau_bottom_ = 0.0, mean_tau_top_ = 0.0;  ///< mean wall-stress deviations
};

}  // namespace densus
