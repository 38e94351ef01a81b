#pragma once
/// The fluid of the paper coupled to the time step: drag + Archimedes on every bulk grain,
/// integrated exactly inside the half kicks, and the fluid profile u_f(y) fed by the very
/// impulses the grains received (PRL 109, 118305, "Numerical model" (ii)-(iii); Supplemental
/// Material, "Solving the two-phase hydrodynamics model").
///
/// Owned by StepPipeline::fluid, null when the run is dry (eta_f = 0): the dry step then runs
/// exactly as without this file. The integrator calls, in each step (see integrator.hpp):
///     open_step        in one pass over the grains:
///                        the opening half kick  -> J, D, u J into the step ledger; J/dt, c/2
///                                                  and the u_f felt into the grain's deposits
///                        the drift, the save of the half-step velocity
///                        sync_walls             -> no-slip planes and velocities of the profile
///                                                  (the caller has moved the walls)
///                        the predictor half kick -> velocity only
///     (compute_forces: sync_walls, wall_power into injected_power, dissipated_power)
///     close_step       correcting half kick from the saved velocity -> J, D, u J; J/dt, c/2,
///                      u_f into the grain's deposits
///     end_step       closes the ledger; FluidProfile::end_step (a solve every profile_every
///                    steps, by default every step, after the grains' deposits are made);
///                    phi(y) and the c_i are refreshed every refresh_every steps (default 200).
/// The fused passes compute what the separate kicks, drift and copies would, operation for
/// operation: the same bits (the dry step's passes are fused the same way, integrator.cpp).
/// The ledger's sums over the grains are taken in eight fixed lanes, which vectorise (the same
/// bits on every machine; nothing of the trajectory reads them).
///
/// Viscosities. The paper has one fluid: FluidParams::viscosity (the profile's stress) equals
/// DragParams::viscosity (the drag's eta_f). They may differ, to separate the fluid's own
/// stress and its screening length sqrt(eta_profile / (n c)), n grains per area, from the drag
/// (RunParams key fluid_viscosity_factor; campaigns/VISCOUS_BRANCH.md); every ledger below
/// holds either way.
///
/// Kick. Grain i (mass m, drag coefficient c_i) over a half step h, with F the other forces
/// (contacts, ...) held constant and u = (u_f(y_i), 0):
///     v += (F + c_i (u - v)) (h/m) psi1(c_i h/m)            exact solution, drag.hpp
/// so there is no stability limit from the drag (integrator.hpp). Rotation keeps the plain kick:
/// the paper has no rotational drag. Wall grains feel no drag: their centres lie on the
/// no-slip lines, where u_f is the wall velocity, so their slip is zero; the fluid's stress on
/// the walls enters through wall_power().
///
/// Momentum. Every recorded kick deposits exactly the x-impulse J_i it gave grain i, as the
/// force J_i/dt at the grain's height of that kick, into FluidProfile (FluidProfile::deposit_at:
/// shared between the two nodes of its slab with the weights that interpolate u_f there),
/// together with c_i/2 (each of the two recorded half kicks of a step carries half of the
/// step's d(J/dt)/du, c_i h/dt) and the u_f it felt, for the semi-implicit solve: what the
/// grains receive from the fluid, the fluid loses (its walls supply the loads of the solve,
/// tau_top - tau_bottom = sum_k Q_k: the deposits, plus with semi_implicit their linearised
/// response to the new profile; test MomentumGivenToTheGrainsIsTakenFromTheFluid replays it
/// kick by kick). The predictor kick is discarded by the integrator and deposits nothing. The
/// y-impulse of the drag is not deposited: the x-averaged fluid has no y-momentum equation
/// (its pressure takes the y-balance), as in the Supplemental Material.
///
/// Deposits in each grain's own sums. Between two solves (profile_every steps) a grain mostly
/// stays in one slab, and its kicks' deposits are linear in the interpolation weights
/// (1 - frac, frac): so each grain adds its kicks into sums of its own (FluidProfile::
/// SlabMoments: one vectorised pass a kick, no scatter), which go into the profile's node sums
/// when the grain changes slab and ahead of each solve. The same loads up to the order of the
/// additions; a scatter of seven node sums per grain and kick (~3 ns a grain a step at 1000
/// grains, record_kick) was the largest part of the fluid's cost. With a solve every step (the
/// default) the sums go into the profile every step, one scatter a step instead of two. The
/// sums are part of state(), so a resumed run adds as the original did.
///
/// Local volume fraction phi(y). On the profile's slabs (n_slabs across the gap between the
/// wall-grain centre lines), the solid area of slab j is the exact area of every disk inside
/// it (circular segments; overlaps counted twice), bulk and wall grains alike: the half of each
/// wall grain inside the gap is solid the fluid cannot occupy. phi_j is that area over the
/// slab's, averaged over the band of about one mean diameter centred on slab j (2k + 1 slabs,
/// k = round(d/(2 dy) - 1/2); the slab itself for dy >= d), so that thin slabs, which the
/// fluid needs (see below), do not resolve the layering of single rows. phi_j is capped at
/// max_volume_fraction (capped_slabs() counts how often). With
/// DragParams::archimedes_sphere_volume the factor's phi is formed the same way from each
/// grain's area weighted by 2 d_i/3 (its sphere's volume); phi(y) itself stays the area
/// fraction. phi and the per-grain
/// c_i = drag_coefficient(params, d_i, phi(y_i)) are snapshots, taken at construction and
/// every refresh_every steps (default 200, the paper's sampling window).
///
/// Ledger (drag.hpp). Along the exact trajectory of each kick, Delta(m v^2/2) = F X + u J - D
/// with D = int c (u - v)^2 dt >= 0. The kick is bilinear in the slip u - v and in F, so each
/// grain's J and D are a few products with per-grain coefficients, taken from the tested kernel
/// exponential_kick_ledger() with unit inputs whenever c_i or h change. Per step:
///     drag_power     = (D_first + D_correct)/dt          Gamma_d+A, x and y
///     to_grain_power = (u J_first + u J_correct)/dt      power the fluid gives the grains
///     wall_power     = L_x (tau_top V_top - tau_bottom V_bottom)   power the walls give the fluid
///     dissipated_power = L_x int eta_f (du/dy)^2 dy                 Gamma_fluid
/// The grains' balance is exact per kick (measured: 1e-5-1e-4 of the injected power in a
/// sheared suspension at I = 10^-2, the contacts' O(dt^2) included; the contacts alone close
/// to ~1e-4 at any I since their springs' truncation and release are counted,
/// contact_luding.hpp). The fluid's balance, wall_power = dissipated_power + to_grain_power,
/// is exact for a solved profile against the loads it was solved with, and, since the loads
/// use the interpolation weights, against the power the grains receive at their own heights
/// (fluid_profile.hpp): no slab-discretisation error at any slab width. What remains is that
/// the loads are last step's forces, linearised: with the default profile (semi-implicit,
/// solved every step, memory 1) the fluid's balance closes to
/// ~1e-4 of the injected power, from slabs of d to d/6 (test_viscous_shear.cpp; the earlier
/// slab-centre version missed by 2-7 % with slabs of d, 1 % with d/3).
///
/// Convergence of the profile (not a limit on dt). FluidProfile's default semi_implicit scheme
/// is a Newton step: with each kick's force J/dt the grain deposits c_i/2 (two recorded half
/// kicks a step) and the u_f it felt, so the solve includes the grains' drag response
/// c_i (u_new - u_seen). c_i bounds the true response of the deposits to u_f (held grains give
/// c_i; grains that follow the fluid give less, down to m/dt for c_i dt/m >> 1), which is what
/// makes every solve contract, at any eta_f and any profile_every / profile_memory, and
/// converge in one solve for held grains (fluid_profile.hpp). Solve every step (the default):
/// over a window much longer than the drag time m/c_i (~5 steps at eta_f = 10) the grains
/// follow the fluid, the solve over-predicts their response, and the profile then converges at
/// ~1/G per solve only (measured with 200 steps a solve, memory 10: stable, but the fluid's
/// balance off by O(1) for the first strain). The paper's explicit fixed point
/// (ProfileScheme::explicit_paper) leaves the response out: a deviation a sin(pi y/H) of u_f
/// comes back as -G a with
///     G = (sum_i c_i)/(eta_f L_x H) (H/pi)^2  ~ 11 phi/(1 - phi) (H/pi)^2    (profile_gain())
/// independent of eta_f: G ~ 1100 for 200 grains (H ~ 15 d), ~ 5000 for 1000 (H ~ 33 d). The
/// running mean of profile_memory solves keeps it bounded only for profile_memory > ~G, and even
/// then it rings with period profile_memory: the slip is wrong by O(1) while the velocity looks
/// right, and the fluid's balance misses by 15-50 % of the injected power (200 grains,
/// eta_f = 10, I = 10^-2, the paper's 200 x 10^4); shorter memories blow up.
/// phi and the c_i are refreshed on their own clock, refresh_every steps (default 200, the
/// paper's sampling window), not at every solve: phi of thin slabs costs a few circular
/// segments per grain, and it changes on the time the grains take to move.
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/drag.hpp"
#include "engine/fluid_profile.hpp"

namespace densus {

struct Scene;
struct HalfStep;

class FluidCoupling {
 public:
  /// Largest slab volume fraction used in the Archimedes factor 1/(1 - phi).
  static constexpr double max_volume_fraction = 0.95;
  /// Steps between two refreshes of phi and the c_i when the caller passes 0.
  static constexpr int default_refresh_every = 200;

  /// The profile starts as Couette between the scene's walls; phi and c_i from the scene, then
  /// refreshed every refresh_every steps (0: default_refresh_every). Throws
  /// std::invalid_argument if the parameters are inconsistent or the scene has no gap.
  FluidCoupling(const FluidParams& fluid, const DragParams& drag, const Scene& s,
                int refresh_every = 0);

  /// Sets the profile's no-slip planes (wall body heights) and wall x-velocities.
  void sync_walls(const Scene& s);
  /// Steps 1-4 of the step for the bulk grains' translation (integrator.hpp), in one pass: the
  /// recorded opening half kick over dt/2 with the exact drag (see above) and the profile as it
  /// was, the drift over dt, the half-step velocities saved into half.vx, half.vy, then
  /// sync_walls to the walls the caller has already moved and the predictor half kick. The
  /// bulk grains' fx and fy are left zero (the predictor is the last reader of F(t)). The
  /// opening kick adds J, D and u J to the step ledger and its deposits to the grains' own
  /// (see "Deposits in each grain's own sums").
  void open_step(Scene& s, HalfStep& half);
  /// Step 7 for the bulk grains' translation: v = the saved half-step velocity, then the
  /// recorded closing half kick with F(t + dt).
  void close_step(Scene& s, const HalfStep& half);
  /// Ends the step: closes the ledger (powers over s.dt), advances the profile, and refreshes
  /// phi and the c_i every refresh_every steps.
  void end_step(const Scene& s);
  /// Recomputes phi(y) and every bulk grain's c_i from the current positions.
  void refresh(const Scene& s);

  /// Gamma_d+A of the last complete step, (D_first + D_correct)/dt.
  double drag_power() const { return drag_power_; }
  /// Power given by the fluid to the grains in the last complete step, sum u J / dt.
  double to_grain_power() const { return to_grain_power_; }
  /// x-impulse given by the fluid to the grains in the last complete step (= deposited x dt).
  double step_impulse_x() const { return step_impulse_x_; }
  /// Power fed by the walls into the fluid, L_x (tau_top V_top - tau_bottom V_bottom).
  double wall_power(const Scene& s) const;
  /// Gamma_fluid of the whole cell, L_x FluidProfile::dissipated_power().
  double dissipated_power() const { return lx_ * profile_.dissipated_power(); }
  /// G of the explicit_paper profile iteration (see above), from the last refresh; its ring
  /// memory keeps it bounded only for profile_memory > ~G. (semi_implicit needs no such bound.)
  double profile_gain() const;

  const FluidProfile& profile() const { return profile_; }
  /// What the coupling carries from step to step (the profile's state, phi, the c_i and their
  /// refresh clock, the grains' deposits, the dilation it follows), as named vectors for a
  /// checkpoint.
  std::map<std::string, std::vector<double>> state() const;
  /// Restores state() on a coupling built for the same scene; the next steps are then
  /// bit-identical to the saved run's. Throws std::invalid_argument on a mismatch.
  void restore(const std::map<std::string, std::vector<double>>& state, const Scene& s);
  /// Drops the profile's memory and the deposits not yet solved, the grains' included: u_f
  /// becomes linear Couette (e.g. when a run continues from another point).
  void reset_to_couette();
  /// Preparation only (run protocol, dilation_strain): with on, the drag's vertical slip is
  /// taken against the affine dilation of the cell, u_y = v_y^top (y - y_bottom)/H, instead of
  /// u_y = 0. The paper's one-dimensional fluid resists every change of the gap with the drag
  /// of all the grains, so a sheared packing reaches its steady gap only on the Darcy time
  /// ~ eta_f N H/L_x (~10^2 strains for N = 1000 at J ~ 0.1); following the dilation removes
  /// that one mode's resistance and nothing else. The ledger is not closed while on.
  void set_follow_dilation(bool on) { follow_dilation_ = on; }
  bool follows_dilation() const { return follow_dilation_; }
  const DragParams& drag_params() const { return drag_; }
  /// phi per slab of the profile, from the last refresh.
  const std::vector<double>& volume_fraction() const { return phi_; }
  /// Slabs capped at max_volume_fraction at the last refresh.
  int capped_slabs() const { return capped_; }
  /// c of bulk grain i (particle index), from the last refresh.
  double drag_coefficient_of(std::size_t i) const { return grain_.c[i - first_]; }

 private:
  /// Per-grain coefficients of one half kick of length h_ (see the ledger above): with slip
  /// s = u - v and other force f,  v += (f + c s) k,  J = s j_slip + f j_force,
  /// D = s (s d_slip - f d_cross) + f^2 d_force.
  struct GrainKicks {  // by grain, from first_ (structure of arrays: the kick vectorises)
    std::vector<double> c, k, j_slip, j_force, d_slip, d_cross, d_force;
    void resize(std::size_t n);
  };
  /// What a recorded kick leaves per grain for the deposits (open_step, close_step).
  struct KickRecord {
    std::vector<double> t, u, impulse;
    void resize(std::size_t n);
  };
  /// Each grain's deposits since its sums began, by grain from first_: the fields of
  /// FluidProfile::SlabMoments as arrays, and the slab they fall in (-1: none yet).
  struct GrainDeposits {
    std::vector<int> slab;
    std::vector<double> force, force_frac, drag_u, drag_u_frac, drag, drag_frac, drag_frac2;
    /// n grains with empty sums.
    void clear(std::size_t n);
    std::vector<std::vector<double>*> sums();
    std::vector<const std::vector<double>*> sums() const;
  };
  /// Recomputes every grain's kick coefficients from its c for a half kick of h.
  void set_half_step(const Scene& s, double h);
  /// The ledger's sums of the kick just recorded (record_, dissipated_), and its deposits
  /// into the grains' sums (first made into the profile for the grains that changed slab).
  void record_kick(const Scene& s);
  /// Makes grain a's sums (from first_) into the profile's node sums and empties them.
  void deposit_grain(std::size_t a);
  /// Copies u_f at the nodes and the slab geometry for the kicks (after any profile change).
  void cache_profile();

  DragParams drag_;
  FluidProfile profile_;
  double lx_;
  std::size_t first_, last_;  ///< bulk range [first_, last_) the coefficients belong to
  std::vector<double> phi_;
  GrainKicks grain_;
  KickRecord record_;  ///< scratch of a recorded kick
  std::vector<double> dissipated_;  ///< its D per grain, scratch for the ledger's sum
  std::vector<double> node_u_before_;  ///< u_f at the nodes before open_step's sync_walls
  GrainDeposits deposits_;  ///< the grains' deposits not yet made into the profile
  std::vector<double> node_u_;  ///< u_f at the profile's nodes, from cache_profile()
  double y_bottom_ = 0.0, slabs_per_height_ = 0.0;
  bool follow_dilation_ = false;
  double dilation_rate_ = 0.0;  ///< v_y^top / H while following the dilation, else 0
  int capped_ = 0;
  int refresh_every_, steps_since_refresh_ = 0;
  double h_ = -1.0;  ///< half step of the coefficients (-1: none yet)

  // Step ledger: sums over the recorded kicks of the current step, and the last closed step.
  double sum_dissipated_ = 0.0, sum_work_ = 0.0, sum_impulse_ = 0.0;
  double drag_power_ = 0.0, to_grain_power_ = 0.0, step_impulse_x_ = 0.0;
};

/// The coupling for a run, or null when it is dry (both viscosities 0). Throws
/// std::invalid_argument when FluidParams and DragParams disagree on eta_f.
std::unique_ptr<FluidCoupling> make_fluid_coupling(const FluidParams& fluid,
                                                   const DragParams& drag, const Scene& s,
                                                   int refresh_every = 0);

}  // namespace densus
