#include "engine/contact_luding.hpp"

#include <limits>
#include <stdexcept>

#include "engine/units.hpp"

namespace densus {

double reduced_mass(double d1, double d2) {
  const double m1 = pi * d1 * d1 / 4.0, m2 = pi * d2 * d2 / 4.0;
  return m1 * m2 / (m1 + m2);
}

double damping_from_restitution(double e, double kn, double m12) {
  if (!(e > 0.0 && e <= 1.0)) throw std::invalid_argument("restitution must lie in (0, 1]");
  const double le = std::log(e);
  return -le * std::sqrt(4.0 * m12 * kn / (pi * pi + le * le));
}

double contact_time(double kn, double beta_n, double m12) {
  const double eta0 = beta_n / (2.0 * m12);
  const double w2 = kn / m12 - eta0 * eta0;
  return w2 > 0.0 ? pi / std::sqrt(w2) : std::numeric_limits<double>::infinity();
}

double restitution(double kn, double beta_n, double m12) {
  const double tc = contact_time(kn, beta_n, m12);
  return std::isfinite(tc) ? std::exp(-beta_n / (2.0 * m12) * tc) : 0.0;
}

LudingParams luding_from_restitution(double kn, double e, double mu_p) {
  LudingParams c;
  c.kn = kn;
  c.kt = 0.5 * kn;
  c.beta_n = damping_from_restitution(e, kn, reduced_mass(1.0, 1.0));
  c.beta_t = c.beta_n * std::sqrt(c.kt / c.kn);
  c.mu_p = mu_p;
  return c;
}

}  // namespace densus
