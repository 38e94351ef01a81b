#pragma once
/// Viscous drag and Archimedes force on a grain, and their exact (exponential) time update.
///
/// Physics (PRL 109, 118305, "Numerical model" (ii)-(iii)):
///     f_drag  = 3 pi eta_f (u_f(y_i) - u_p,i)              PRL Eq. (1)
///     f_archi = phi/(1 - phi) f_drag                       PRL text (iii), SM Eq. 6
/// so the grain feels f_drag + f_archi = c (u_f - u_p) with c = 3 pi eta_f/(1 - phi), phi the
/// local volume fraction at the grain's height, and u_f = (u_f(y_i), 0). The paper's formula has
/// no size factor: it is written in units of the mean diameter d = 1 (the default). The option
/// stokes_size_factor uses Stokes' 3 pi eta_f d_i instead. Drag on the rotation is not in the
/// paper, so omega is left alone.
///
/// Stability. An explicit update of m dv/dt = c (u - v) is stable only for c dt/m < 2 (and
/// accurate only for c dt/m << 1); at eta_f = 10^3 that is far below the contact time step. The
/// kick below is instead the exact solution of m dv/dt = F_other + c (u - v) over a time h with
/// F_other and u held constant:
///     v(h) = u + F_other/c + (v - u - F_other/c) exp(-c h/m),
/// written as v(h) = v + (F_other + c (u - v)) (h/m) psi1(c h/m), psi1(x) = (1 - e^-x)/x, which
/// is the plain kick v += F_other h/m times a factor in (0, 1]: no stability limit, no
/// cancellation as c -> 0, and the steady velocity u + F_other/c for h >> m/c. Use it for both
/// half kicks of velocity Verlet, for vx with u = u_f(y_i) and for vy with u = 0.
///
/// Energy ledger. Along the exact trajectory of the kick, with slip delta = u - v,
///     Delta(m v^2/2) = F_other X + u J - D,
///     X = int v dt,   J = int c delta dt (drag impulse),   D = int c delta^2 dt >= 0,
/// an identity, not an approximation. D is the power dissipated by drag + Archimedes integrated
/// over the kick (Gamma_d+A of PRL Fig. 1): the fluid gives u J, the grain receives the rest.
/// A point value c (u - v)^2 dt, at whichever v, would not close this ledger for large c h/m.
/// For momentum conservation, deposit J/dt (summed over the step's kicks) into FluidProfile.
namespace densus {

/// Parameters of the drag + Archimedes term, units of units.hpp (rho = P = d = 1).
struct DragParams {
  double viscosity = 0.0;           ///< eta_f
  bool stokes_size_factor = false;  ///< false: 3 pi eta_f (paper, d = 1); true: 3 pi eta_f d_i
  bool archimedes = true;           ///< add f_archi = phi/(1 - phi) f_drag
  /// phi in that factor: 0 = the local phi(y) at the grain (the paper's text); a value in
  /// (0, 1) holds it fixed for every grain, a reading under which the drag factor does not
  /// follow the packing (campaigns/VISCOUS_BRANCH.md).
  double archimedes_phi = 0.0;
  /// The local phi of that factor read as the grains' volume fraction as spheres of their
  /// diameters in a layer one mean diameter thick, V_p = pi d_i^3/6 (the drag 3 pi eta_f is a
  /// sphere's): each grain's area in a slab weighted by 2 d_i/3, so phi_sphere = (2/3)
  /// <d^3>/<d^2> phi = 0.77 phi for diameters uniform in [0.5, 1.5]. false: the area
  /// fraction, phi itself (FluidCoupling::refresh computes either).
  bool archimedes_sphere_volume = false;

  /// Throws std::invalid_argument naming the inconsistent field.
  void validate() const;
};

/// c such that f_drag + f_archi = c (u_f - u_p): 3 pi eta_f [d_i] [/(1 - phi_local)].
/// Throws std::domain_error unless 0 <= phi_local < 1 (only checked with Archimedes on).
double drag_coefficient(const DragParams& params, double diameter, double phi_local);

/// Largest time step of an explicit drag update, 2 m/c (infinite for c = 0).
double explicit_drag_dt_limit(double c, double m);

/// Instantaneous drag + Archimedes force c (u - v).
inline double drag_force(double c, double u_fluid, double v) { return c * (u_fluid - v); }

/// What one exact kick did, for the ledgers (see the file comment).
struct DragKick {
  double impulse = 0.0;       ///< J = int c (u - v) dt, received by the grain from the fluid
  double dissipated = 0.0;    ///< D = int c (u - v)^2 dt >= 0
  double displacement = 0.0;  ///< X = int v dt
};

/// psi1(x) = (1 - e^-x)/x = int_0^1 e^{-x s} ds, with psi1(0) = 1; accurate for all x >= 0.
double relaxation_factor(double x);

/// Exact update of m dv/dt = f_other + c (u_fluid - v) over h, f_other and u_fluid held
/// constant: v += (f_other + c (u_fluid - v)) (h/m) psi1(c h/m). c = 0 is the plain kick.
void exponential_kick(double c, double m, double u_fluid, double f_other, double h, double& v);

/// The same kick with hm_psi1 = (h/m) psi1(c h/m) precomputed, so that vx and vy of one grain
/// share one exponential.
inline void exponential_kick_scaled(double c, double hm_psi1, double u_fluid, double f_other,
                                    double& v) {
  v += (f_other + c * (u_fluid - v)) * hm_psi1;
}

/// The same kick (bit-identical v) plus its exact ledger J, D, X (see the file comment).
DragKick exponential_kick_ledger(double c, double m, double u_fluid, double f_other, double h,
                                 double& v);

}  // namespace densus
