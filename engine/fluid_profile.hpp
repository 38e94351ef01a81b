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
/// with no slip on both walls (the SM's constant stress tau_0, SM Eq. 7).
/// Sign check: a grain at rest in a moving fluid gets f_drag > 0 along the flow, so F_x > 0 and
/// u is convex there: the fluid is slowed towards the grain (test
/// FluidCoupling.FluidIsSlowedTowardsGrainsAtRest).
///
/// Discretisation (linear finite elements). The gap [y_bottom, y_top] (height H, which changes
/// slowly) is cut into n_slabs equal slabs of height dy; u lives on the n_slabs + 1 slab
/// boundaries ("nodes") in the reduced coordinate s = (y - y_bottom)/H, so it follows the gap
/// when H changes, and is linear in between (velocity()). A grain force f at height y is shared
/// between the two nodes of its slab with the same weights (1 - t, t) that interpolate u at y
/// (deposit(), deposit_at()); a slab total (deposit_slab()) goes half to each node, which is
/// the exact load of a force density constant in the slab. With Q_k the load of node k per unit
/// length along x and per step, the node equations and the wall stresses are
///     eta_f (u_{k+1} - 2 u_k + u_{k-1})/dy = Q_k          k = 1 .. n-1,  u_0 = V_b, u_n = V_t,
///     tau_bottom = eta_f (u_1 - u_0)/dy - Q_0,   tau_top = eta_f (u_n - u_{n-1})/dy + Q_n.
/// For slab totals this is exactly the SM's double integral of the piecewise-constant <F_x>
/// (tests: exact at the nodes for uniform forcing, second order for smooth forcing). Two exact
/// discrete identities follow by summation (tests WallsCarryTheForceOnTheGrains and
/// DiscreteEnergyLedgerIsExact):
///     momentum  tau_top - tau_bottom = sum_k Q_k,
///     energy    tau_top V_t - tau_bottom V_b = Gamma_fluid + sum_k u_k Q_k,
/// and, because the loads use the interpolation weights, sum_k u_k Q_k = sum_i u_f(y_i) f_i/L_x:
/// the power the solved fluid loses to the loads is exactly the power the grains receive at
/// their own heights, at any slab width.
///
/// Schemes (FluidParams::scheme).
///  * explicit_paper, the SM's fixed point: Q_k are the deposited forces, sampled over
///    profile_every steps, integrated twice. The grains' response to the new profile is not in
///    the solve, so for grains that do not follow the fluid within one solve a deviation
///    a sin(pi y/H) comes back as -G a, G = (sum c_i)/(eta_f L_x H) (H/pi)^2 ~ 11 phi/(1 - phi)
///    (H/pi)^2, independent of eta_f (FluidCoupling::profile_gain(); ~10^3 for 200 grains). The
///    memory mean keeps it bounded only for profile_memory >~ G, and even then it rings with
///    period profile_memory: the slip, and with it the fluid's stresses and power, is off by O(1).
///  * semi_implicit (default), a Newton step: with each force f_i the caller deposits its drag
///    coefficient c_i = df_i/du and the velocity u_i it saw, and the solve uses the linearised
///    loads
///        Q_k(u) = sum_i w_ik [f_i + c_i (u(y_i) - u_i)]    (w_ik the weights above)
///    i.e. the tridiagonal system (eta_f/dy) D2 u - C u = P - B with the consistent drag matrix
///    C_kl = sum_i c_i w_ik w_il, P_k = sum_i w_ik f_i, B_k = sum_i w_ik c_i u_i (Thomas
///    algorithm, no-slip Dirichlet walls; -(eta_f/dy) D2 + C is symmetric positive definite, so
///    no pivoting is needed). Q_k and the wall stresses above use Q_k(u) at the solution, so a
///    steady profile loses exactly sum_i u(y_i) f_i: the fluid ledger closes with the grains'.
///    Trade-off: when the Brinkman length is below the slab height (C_k,k+1 > eta_f/dy, i.e.
///    sum of c_i/4 in a slab > eta_f L_x/dy; dense packings have 0.1-0.4 d) the matrix is not an
///    M-matrix and the profile can overshoot the walls' and grains' velocities slightly (a few
///    % in test SemiImplicitConvergesWhenTheGrainsFollowTheFluid). Lumping the drag on the
///    nodes would keep a maximum principle, but it adds sum_i c_i w_i0 w_i1 (u_{j+1} - u_j)^2 to
///    the fluid's losses, measured at 5 % (slabs of d/3) to 10-19 % (slabs of d) of the injected
///    power in a sheared suspension; the consistent matrix closes it to 1e-4.
///
/// Stability of semi_implicit (the property the tests check). Let the true response of the
/// deposits be Q = Q_used + C_true (u - u_used), with 0 <= C_true <= C: each grain's deposit
/// responds to its u(y_i) by at most its drag coefficient (held grains give C_true = C, grains
/// that follow the fluid less). The error of a solve is (L + C)^-1 (C - C_true) times the error
/// of the profile used, L = -(eta_f/dy) D2 > 0, whose eigenvalues lie in [0, 1): every solve
/// contracts, for any eta_f, slab width, profile_every and profile_memory, and converges in ONE
/// solve when the grains are held (C_true = C). The memory mean of the last M solves stays
/// contracting for any M: the modes of e_{n+1} = r (e_n + ... + e_{n-M+1})/M with |r| < 1 solve
/// z^M = (r/M)(z^{M-1} + ... + 1), whose roots all have |z| < 1. Grains that follow the fluid
/// make the coupled state relax at the mixture's own rate (their inertia against the fluid's
/// viscosity), not faster. Solved every step, the loads are the grains' forces of the step
/// before, linearised, so the fluid ledger closes up to the change of the grains' forces over
/// one step (tests/physics/test_viscous_shear.cpp measures it).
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
/// slabs); the running sum is recomputed from the ring once per wrap, so it cannot drift. With
/// semi_implicit the memory is not needed for stability (default 1); a longer one only makes the
/// profile lag (it is then a time average, as in the paper).
///
/// Defaults: semi_implicit, profile_every = 1, profile_memory = 1, slabs of d/3 (n_slabs = 0,
/// slab_height = 1/3; at least 4 slabs). The profile is solved every step from the last step's
/// forces, so it follows the grains as the inertia-free fluid of the model does, and the loads
/// are never older than one step (a longer profile_every lets the grains follow the fluid within
/// a solve, which slows the convergence to ~1/G per solve, FluidCoupling; a longer memory lags).
/// Slabs of d/3 so that the fluid's Brinkman length, 0.1-0.4 d in a dense packing, is not far
/// below the grid; the energy balance does not depend on it (it closes to ~1e-4 from slabs of d
/// to d/6), and neither did the fluid's share of the dissipation beyond its fluctuations
/// (0.57-0.64 over single strains, 200 grains, I/J = 0.1). The solve is O(n_slabs) a step, far
/// below the grains' cost. The paper's protocol is FluidParams::paper(): explicit_paper, 200
/// steps a solve, memory 10^4.
#include <algorithm>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace densus {

/// How a new profile is solved from the deposits (see the file comment).
enum class ProfileScheme {
  semi_implicit,   ///< Newton solve with the deposited drag coefficients (default)
  explicit_paper,  ///< the SM's double integral of the sampled forces (memory-damped fixed point)
};

/// Parameters of the fluid profile solver, in the units of units.hpp (rho = P = d = 1).
struct FluidParams {
  double viscosity = 0.0;  ///< eta_f, fluid viscosity (= 1/(I/J) in these units)
  ProfileScheme scheme = ProfileScheme::semi_implicit;
  int profile_every = 1;   ///< steps of deposits averaged into one solve (SM: 200)
  int profile_memory = 1;  ///< number of solved profiles averaged into the one in use
                           ///< (SM: 10^4); memory = profile_every x profile_memory steps
  int n_slabs = 0;         ///< slabs across the gap; 0: slabs_for(gap) picks them from slab_height
  double slab_height = 1.0 / 3.0;  ///< target slab height [d] when n_slabs = 0
  double central_band = 0.5;  ///< centred fraction of the gap used by mean_fluid_shear_stress

  /// Throws std::invalid_argument naming the first inconsistent field.
  void validate() const;
  /// n_slabs if > 0, else max(4, round(gap/slab_height)).
  int slabs_for(double gap) const;
  /// The Supplemental Material's protocol: explicit_paper, profile_every 200, memory 10^4.
  static FluidParams paper(double viscosity, int n_slabs = 0);
};

/// Mean fluid velocity u_f(y) across the gap, solved from the averaged coupling force.
class FluidProfile {
 public:
  /// lx: period of the box along x (the slab volume is lx x slab height). The profile starts as
  /// linear Couette between the wall velocities. The number of slabs is
  /// params.slabs_for(y_top - y_bottom), fixed from then on.
  FluidProfile(const FluidParams& params, double lx, double y_bottom, double y_top, double v_bottom,
               double v_top);

  /// Updates the walls' positions (the no-slip planes) and x-velocities; call once per step.
  void set_walls(double y_bottom, double y_top, double v_bottom, double v_top);

  /// Slab holding height y; heights outside the gap go to the nearest edge slab.
  int slab_of(double y) const;
  /// Adds the x-force exerted by the fluid on one grain at height y (its drag + Archimedes,
  /// i.e. f_drag_x/(1 - phi), best the step's mean force from the exponential kick), shared
  /// between the two nodes of its slab by the interpolation weights. Heights outside the gap go
  /// to the nearest wall node. No drag coefficient: semi_implicit treats it as a fixed force.
  void deposit(double y, double fx_coupling);
  /// Adds a slab total (a force density constant in slab `slab`, in [0, n_slabs), or a
  /// per-slab partial sum): half to each of its nodes.
  void deposit_slab(int slab, double fx_coupling) {
    sums_[slab].force += 0.5 * fx_coupling;
    sums_[slab + 1].force += 0.5 * fx_coupling;
  }
  /// The full deposit of one grain at y = node_y(slab) + frac x slab_width() (slab in
  /// [0, n_slabs), frac in [0, 1]): its force fx_coupling, its drag coefficient
  /// drag = d fx_coupling/du (>= 0) and the fluid velocity u_seen it felt. With every recorded
  /// kick depositing its part of the step (e.g. half of c for each of two half kicks), the
  /// sums are per step; explicit_paper ignores drag and u_seen.
  void deposit_at(int slab, double frac, double fx_coupling, double drag, double u_seen) {
    NodeSums& a = sums_[slab];
    NodeSums& b = sums_[slab + 1];
    const double w0 = 1.0 - frac, w1 = frac;
    const double c0 = drag * w0, c1 = drag * w1;
    a.force += fx_coupling * w0;
    b.force += fx_coupling * w1;
    a.drag_u += c0 * u_seen;
    b.drag_u += c1 * u_seen;
    a.drag += c0 * w0;
    b.drag += c1 * w1;
    a.drag_next += c0 * w1;
  }
  /// Sums over kicks that all fell in slab `slab` (each a deposit_at(slab, frac, f, c, u)):
  /// the force, drag and drag x u_seen, each plain and times frac, and the drag times frac^2.
  /// The node sums are linear in them (w0 = 1 - frac, w1 = frac), so one call deposits what
  /// the kicks would have one by one (up to the order of the additions).
  struct SlabMoments {
    double force = 0.0, force_frac = 0.0, drag_u = 0.0, drag_u_frac = 0.0;
    double drag = 0.0, drag_frac = 0.0, drag_frac2 = 0.0;
  };
  void deposit_moments(int slab, const SlabMoments& m) {
    NodeSums& a = sums_[slab];
    NodeSums& b = sums_[slab + 1];
    a.force += m.force - m.force_frac;
    b.force += m.force_frac;
    a.drag_u += m.drag_u - m.drag_u_frac;
    b.drag_u += m.drag_u_frac;
    a.drag += m.drag - 2.0 * m.drag_frac + m.drag_frac2;  // sum c w0^2
    b.drag += m.drag_frac2;                                // sum c w1^2
    a.drag_next += m.drag_frac - m.drag_frac2;             // sum c w0 w1
  }
  /// deposit_at for the height t in slab units (y = node_y(0) + t x slab_width(), t in
  /// [0, n_slabs]): slab floor(t), the top node's t in the last slab.
  void deposit_at_height(double t, double fx_coupling, double drag, double u_seen) {
    const int slab = std::min(static_cast<int>(t), n_slabs_ - 1);
    deposit_at(slab, t - slab, fx_coupling, drag, u_seen);
  }
  /// Ends one step of deposits; every profile_every-th call solves a new profile, pushes it
  /// into the memory and returns true.
  bool end_step();
  /// Whether the next end_step() solves.
  bool solves_at_end_step() const { return pending_steps_ + 1 >= every_; }
  /// Refills the memory with zero deviations: the profile in use becomes linear Couette
  /// (e.g. when a run continues from another point). Pending deposits are dropped.
  void reset_to_couette();

  /// Everything the profile carries from step to step (slab count, pending deposits, memory),
  /// as named vectors for a checkpoint; restore() takes them back bit for bit.
  std::map<std::string, std::vector<double>> state() const;
  /// Restores state(); throws std::invalid_argument if a field is missing or mis-sized.
  void restore(const std::map<std::string, std::vector<double>>& state);

  /// u_f(y): linear interpolation between nodes; the wall velocity outside the gap.
  double velocity(double y) const;
  /// u_f at node j (j = 0..n_slabs): velocity(node_y(j)) without the search.
  double node_velocity(int j) const {
    return v_bottom_ + (v_top_ - v_bottom_) * j / n_slabs_ + mean_dev_[j];
  }
  /// du_f/dy in the slab holding y (the slab-mean shear rate of the profile in use).
  double shear_rate(double y) const;
  /// The fluid's eta_f (FluidParams::viscosity).
  double viscosity() const { return viscosity_; }
  /// tau_f(y) = eta_f du_f/dy, slab mean, in the slab holding y.
  double fluid_shear_stress(double y) const { return viscosity_ * shear_rate(y); }
  /// Mean of tau_f over the centred band of width central_band x H:
  /// eta_f (u(s_hi) - u(s_lo)) / (H (s_hi - s_lo)).
  double mean_fluid_shear_stress() const;
  /// Stress of the fluid on the bottom wall (tau_0 of SM Eq. 7, see above), averaged like the
  /// profile.
  double wall_shear_stress_bottom() const;
  /// Stress of the fluid on the top wall (tau_0 + sum of the loads), averaged like the profile.
  double wall_shear_stress_top() const;
  /// Power dissipated by fluid viscosity per unit length along x,
  /// Gamma_fluid = int_gap eta_f (du/dy)^2 dy = sum_slabs eta_f (du_j/dy)^2 dy (PRL Fig. 1:
  /// eta_f gamma_dot^2 per unit area). For one solved profile it closes the discrete ledger
  /// tau_top V_top - tau_bottom V_bottom = Gamma_fluid + sum_k u_k Q_k exactly (see above).
  double dissipated_power() const;

  ProfileScheme scheme() const { return scheme_; }
  int n_slabs() const { return n_slabs_; }
  double gap() const { return y_top_ - y_bottom_; }
  double slab_width() const { return gap() / n_slabs_; }
  /// Height of node j (slab boundary), j = 0..n_slabs.
  double node_y(int j) const { return y_bottom_ + gap() * j / n_slabs_; }
  /// Number of profiles solved so far.
  long solves() const { return solves_; }
  /// Sum of the loads Q_k of the last solve, per unit length along x and per step (= the
  /// walls' tau_top - tau_bottom of that solve): the deposited forces plus, with semi_implicit,
  /// the linearised change sum_i c_i (u_new(y_i) - u_i).
  double last_total_load() const { return last_total_load_; }

 private:
  /// Per-node sums of the deposits since the last solve (see deposit_at()).
  struct NodeSums {
    double force = 0.0;      ///< P_k: sum_i w_ik f_i
    double drag_u = 0.0;     ///< B_k: sum_i w_ik c_i u_i
    double drag = 0.0;       ///< C_kk: sum_i c_i w_ik^2
    double drag_next = 0.0;  ///< C_k,k+1: sum_i c_i w_ik w_i,k+1
  };
  /// Solves one profile from the pending deposits and pushes it into the memory.
  void solve_and_push();

  ProfileScheme scheme_;
  double viscosity_;
  int every_;
  int memory_;
  int n_slabs_;
  double central_band_;
  double lx_;
  double y_bottom_, y_top_, v_bottom_, v_top_;

  std::vector<NodeSums> sums_;  ///< n_slabs + 1 nodes
  int pending_steps_ = 0;       ///< steps deposited since the last solve
  long solves_ = 0;
  double last_total_load_ = 0.0;
  // Work arrays of the solve (n_slabs + 1 each), kept to avoid allocations per solve.
  std::vector<double> sol_, diag_, rhs_, fresh_;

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
