#include "engine/drag.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "engine/units.hpp"

namespace densus {

namespace {

// Below this x = c h/m the closed forms of psi2 and C lose digits to cancellation (relative
// error ~ eps/x and ~ eps/x^2); above it they are good to ~1e-14. Below it the Taylor series
// of kSeriesTerms terms is good to ~1e-17.
constexpr double kSeriesBelow = 0.5;
constexpr int kSeriesTerms = 17;

// psi2(x) = (1 - psi1(x))/x = int_0^1 s psi1(x s) ds = sum_m (-x)^m/(m+2)!.
constexpr std::array<double, kSeriesTerms> kPsi2 = [] {
  std::array<double, kSeriesTerms> c{};
  double factorial = 2.0;  // (m+2)! at m = 0
  for (int m = 0; m < kSeriesTerms; ++m) {
    c[m] = (m % 2 ? -1.0 : 1.0) / factorial;
    factorial *= m + 3;
  }
  return c;
}();

// C(x) = int_0^1 s^2 psi1(x s)^2 ds = sum_m (-x)^m (2^{m+2} - 2)/(m+3)!.
constexpr std::array<double, kSeriesTerms> kSquare = [] {
  std::array<double, kSeriesTerms> c{};
  double factorial = 6.0;  // (m+3)! at m = 0
  double pow2 = 4.0;       // 2^{m+2} at m = 0
  for (int m = 0; m < kSeriesTerms; ++m) {
    c[m] = (m % 2 ? -1.0 : 1.0) * (pow2 - 2.0) / factorial;
    factorial *= m + 4;
    pow2 *= 2.0;
  }
  return c;
}();

double horner(const std::array<double, kSeriesTerms>& c, double x) {
  double r = c[kSeriesTerms - 1];
  for (int m = kSeriesTerms - 2; m >= 0; --m) r = r * x + c[m];
  return r;
}

double psi2(double x) {
  if (x < kSeriesBelow) return horner(kPsi2, x);
  return (x + std::expm1(-x)) / (x * x);
}

double square_moment(double x) {
  if (x < kSeriesBelow) return horner(kSquare, x);
  const double q = -std::expm1(-x);  // 1 - e^-x
  return (2.0 * x - q * (2.0 + q)) / (2.0 * x * x * x);
}

}  // namespace

void DragParams::validate() const {
  if (!(viscosity >= 0.0) || !std::isfinite(viscosity))
    throw std::invalid_argument("DragParams: viscosity must be finite and >= 0");
  if (!(archimedes_phi >= 0.0 && archimedes_phi < 1.0))
    throw std::invalid_argument("DragParams: archimedes_phi must be in [0, 1) (0: local phi)");
}

double drag_coefficient(const DragParams& params, double diameter, double phi_local) {
  double c = 3.0 * pi * params.viscosity;  // PRL Eq. (1), in units of the mean diameter
  if (params.stokes_size_factor) c *= diameter;
  if (params.archimedes) {  // f_drag + f_archi = f_drag/(1 - phi), PRL (iii)
    if (params.archimedes_phi > 0.0) phi_local = params.archimedes_phi;
    if (!(phi_local >= 0.0 && phi_local < 1.0))
      throw std::domain_error("drag_coefficient: local volume fraction " +
                              std::to_string(phi_local) + " outside [0, 1)");
    c /= 1.0 - phi_local;
  }
  return c;
}

double explicit_drag_dt_limit(double c, double m) {
  return c > 0.0 ? 2.0 * m / c : std::numeric_limits<double>::infinity();
}

double relaxation_factor(double x) {
  if (x < 1e-5) return 1.0 - 0.5 * x * (1.0 - x / 3.0);  // Taylor, error x^3/24
  return -std::expm1(-x) / x;
}

void exponential_kick(double c, double m, double u_fluid, double f_other, double h, double& v) {
  const double hm_psi1 = h / m * relaxation_factor(c * h / m);
  exponential_kick_scaled(c, hm_psi1, u_fluid, f_other, v);
}

DragKick exponential_kick_ledger(double c, double m, double u_fluid, double f_other, double h,
                                 double& v) {
  // Slip delta = u - v obeys d(delta)/dt = a - (c/m) delta with a = -f_other/m, so with
  // x = c h/m and t = h s:  delta(t) = delta0 e^{-x s} + a h s psi1(x s).
  const double x = c * h / m;
  const double psi1 = relaxation_factor(x);
  const double delta0 = u_fluid - v;
  const double ah = -f_other / m * h;
  // int_0^h delta dt = h (delta0 psi1(x) + a h psi2(x))
  const double slip_integral = h * (delta0 * psi1 + ah * psi2(x));
  // int_0^h delta^2 dt = h (delta0^2 psi1(2x) + 2 delta0 a h B + (a h)^2 C), where
  // B = int_0^1 s e^{-xs} psi1(xs) ds = psi1(x)^2/2 and C = int_0^1 s^2 psi1(xs)^2 ds.
  const double square_integral = h * (delta0 * delta0 * relaxation_factor(2.0 * x) +
                                      delta0 * ah * psi1 * psi1 + ah * ah * square_moment(x));
  DragKick kick;
  kick.impulse = c * slip_integral;
  kick.dissipated = c * square_integral;
  kick.displacement = u_fluid * h - slip_integral;
  exponential_kick_scaled(c, h / m * psi1, u_fluid, f_other, v);
  return kick;
}

}  // namespace densus
