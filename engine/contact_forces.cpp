#include "engine/contact_forces.hpp"

#include <algorithm>
#include <stdexcept>

#include "engine/scene.hpp"

namespace densus {

ContactForces::ContactForces(const LudingParams& c) : params_(c) {
  if (!(c.kn > 0.0) || !(c.kt >= 0.0) || !(c.beta_n >= 0.0) || !(c.beta_t >= 0.0) ||
      !(c.mu_p >= 0.0))
    throw std::invalid_argument(
        "contact law: need kn > 0 and kt, beta_n, beta_t, mu_p >= 0");
}

double ContactForces::accumulate(Scene& s) {
  pairs_recorded_ = record_pairs_;
  if (record_pairs_) {
    pairs_.clear();
    return evaluate<true>(s);
  }
  return evaluate<false>(s);
}

const PairForces& ContactForces::pairs() const {
  if (!pairs_recorded_)
    throw std::logic_error(
        "contacts: the last evaluation recorded no pair forces; call set_record_pairs(true) "
        "before the step whose stress is sampled");
  return pairs_;
}

template <bool Record>
double ContactForces::evaluate(Scene& s) {
  const Particles& p = s.particles;
  Forces& f = s.forces;
  NeighbourList& nl = s.neighbours;
  const Box box = s.box;
  const double dt = s.dt;
  double power = 0.0, worst = 0.0;
  std::size_t n_contacts = 0, n_sliding = 0, n_bulk = 0;
  const std::size_t n_pairs = nl.size();
  for (std::size_t k = 0; k < n_pairs; ++k) {
    const std::uint32_t i = nl.first[k], j = nl.second[k];
    const double dx = box.wrap_dx(p.x[i] - p.x[j]);
    const double dy = p.y[i] - p.y[j];
    const double reach = p.radius[i] + p.radius[j];
    const double d2 = dx * dx + dy * dy;
    if (d2 >= reach * reach) {
      nl.history[k] = 0.0;  // the contact opened: forget its spring
      continue;
    }
    const double dist = std::sqrt(d2);
    const ContactResult r =
        luding_contact(params_, dx, dy, dist, p.radius[i], p.radius[j], p.vx[i] - p.vx[j],
                       p.vy[i] - p.vy[j], p.omega[i], p.omega[j], dt, nl.history[k]);
    f.fx[i] += r.fx;
    f.fy[i] += r.fy;
    f.fx[j] -= r.fx;
    f.fy[j] -= r.fy;
    f.torque[i] += r.torque_i;
    f.torque[j] += r.torque_j;
    power += r.power_dissipated;
    ++n_contacts;
    n_sliding += r.sliding;
    n_bulk += (p.kind[i] == Kind::bulk && p.kind[j] == Kind::bulk);
    worst = std::max(worst, (reach - dist) / (2.0 * std::min(p.radius[i], p.radius[j])));
    if constexpr (Record) {
      pairs_.i.push_back(i);
      pairs_.j.push_back(j);
      pairs_.fx.push_back(r.fx);
      pairs_.fy.push_back(r.fy);
      pairs_.sliding.push_back(r.sliding);
    }
  }
  contacts = n_contacts;
  sliding = n_sliding;
  bulk_contacts = n_bulk;
  max_relative_overlap = worst;
  return power;
}

}  // namespace densus

namespace densus {
double contact_elastic_energy(const Scene& s, const LudingParams& c) {
  const Particles& p = s.particles;
  const NeighbourList& nl = s.neighbours;
  double e = 0.0;
  for (std::size_t k = 0; k < nl.size(); ++k) {
    const std::uint32_t i = nl.first[k], j = nl.second[k];
    const double dx = s.box.wrap_dx(p.x[i] - p.x[j]), dy = p.y[i] - p.y[j];
    const double overlap = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy);
    if (overlap > 0.0) e += 0.5 * c.kn * overlap * overlap + 0.5 * c.kt * nl.history[k] * nl.history[k];
  }
  return e;
}
}  // namespace densus
