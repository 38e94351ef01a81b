#include "engine/contact_forces.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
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
  const LudingParams c = params_;
  // Local __restrict pointers: the vectors' data pointers are loaded once, not after every store.
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict vx = p.vx.data();
  const double* __restrict vy = p.vy.data();
  const double* __restrict omega = p.omega.data();
  const double* __restrict radius = p.radius.data();
  const Kind* __restrict kind = p.kind.data();
  const std::uint32_t* __restrict first = nl.first.data();
  const std::uint32_t* __restrict second = nl.second.data();
  double* __restrict history = nl.history.data();
  double* __restrict fx = f.fx.data();
  double* __restrict fy = f.fy.data();
  double* __restrict torque = f.torque.data();
  // Pass 1, branch-free over every listed pair: which pairs touch (their indices, in order,
  // into touching_), and the spring of every open pair forgotten. Pass 2 evaluates only the
  // touching pairs, in the same order: the same arithmetic as one loop with a branch, without
  // the mispredicted branch and with the few registers of a short loop.
  const std::size_t n_pairs = nl.size();
  touching_.resize(n_pairs);
  std::uint32_t* __restrict touching = touching_.data();
  const double lx = box.lx, half = 0.5 * box.lx;
  std::size_t n_contacts = 0;
  double released = 0.0;  // sum of xi^2 of the springs forgotten at this evaluation
  for (std::size_t k = 0; k < n_pairs; ++k) {
    const std::uint32_t i = first[k], j = second[k];
    const double d = x[i] - x[j];
    // Box::wrap_dx; GCC branches here, and a select would cost more than the rare mispredicted
    // pair straddling the seam (measured).
    const double dx = d > half ? d - lx : (d < -half ? d + lx : d);
    const double dy = y[i] - y[j];
    const double reach = radius[i] + radius[j];
    const bool touch = !(dx * dx + dy * dy >= reach * reach);  // a NaN counts as touching
    touching[n_contacts] = static_cast<std::uint32_t>(k);
    n_contacts += touch;
    // history[k] = touch ? history[k] : 0 on the bits, so that an open spring is +0 exactly
    const std::uint64_t keep = -static_cast<std::uint64_t>(touch);
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(history[k]);
    history[k] = std::bit_cast<double>(bits & keep);
    // The spring an opening pair forgets takes its energy kt xi^2/2 with it: dissipated.
    const double gone = std::bit_cast<double>(bits & ~keep);
    released += gone * gone;
  }
  double power = 0.5 * c.kt * released / dt, worst = 0.0;
  std::size_t n_sliding = 0, n_bulk = 0;
  for (std::size_t m = 0; m < n_contacts; ++m) {
    const std::uint32_t k = touching[m];
    const std::uint32_t i = first[k], j = second[k];
    const double dx = box.wrap_dx(x[i] - x[j]);
    const double dy = y[i] - y[j];
    const double ri = radius[i], rj = radius[j];
    const double reach = ri + rj;
    const double dist = std::sqrt(dx * dx + dy * dy);
    const ContactResult r = luding_contact(c, dx, dy, dist, ri, rj, vx[i] - vx[j], vy[i] - vy[j],
                                           omega[i], omega[j], dt, history[k]);
    fx[i] += r.fx;
    fy[i] += r.fy;
    fx[j] -= r.fx;
    fy[j] -= r.fy;
    torque[i] += r.torque_i;
    torque[j] += r.torque_j;
    power += r.power_dissipated;
    n_sliding += r.sliding;
    n_bulk += (kind[i] == Kind::bulk && kind[j] == Kind::bulk);
    worst = std::max(worst, (reach - dist) / (2.0 * std::min(ri, rj)));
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
