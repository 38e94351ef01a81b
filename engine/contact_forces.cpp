#include "engine/contact_forces.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "engine/scene.hpp"
#include "engine/simd.hpp"
#include "engine/touching_pairs.hpp"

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

void ContactForces::Batch::resize(std::size_t n) {
  for (auto* v : {&fx, &fy, &torque_i, &torque_j, &power, &xi, &sliding, &overlap}) v->resize(n);
}

namespace detail {
/// Pass 2a of the kernel: Luding's law for the touching pairs touching[0, count), with no
/// store into a grain's arrays, so that the loop vectorises (gathers of the grains' state,
/// contiguous stores of the output), for AVX-512 and AVX2 too (engine/simd.hpp: the same bits).
DENSUS_SIMD_CLONES void luding_batch(
    const LudingParams c, double dt, double lx, std::size_t count,
    const std::uint32_t* __restrict touching, const std::uint32_t* __restrict first,
    const std::uint32_t* __restrict second, const double* __restrict x,
    const double* __restrict y, const double* __restrict vx, const double* __restrict vy,
    const double* __restrict omega, const double* __restrict radius,
    const double* __restrict history, double* __restrict fx, double* __restrict fy,
    double* __restrict torque_i, double* __restrict torque_j, double* __restrict power,
    double* __restrict xi_out, double* __restrict sliding, double* __restrict overlap) {
  const double half = 0.5 * lx;
  for (std::size_t m = 0; m < count; ++m) {
    const std::uint32_t k = touching[m];
    const std::uint32_t i = first[k], j = second[k];
    const double d = x[i] - x[j];
    const double dx = d > half ? d - lx : (d < -half ? d + lx : d);  // Box::wrap_dx
    const double dy = y[i] - y[j];
    const double ri = radius[i], rj = radius[j];
    const double dist = std::sqrt(dx * dx + dy * dy);
    double xi = history[k];
    const ContactResult r = luding_contact(c, dx, dy, dist, ri, rj, vx[i] - vx[j], vy[i] - vy[j],
                                           omega[i], omega[j], dt, xi);
    fx[m] = r.fx;
    fy[m] = r.fy;
    torque_i[m] = r.torque_i;
    torque_j[m] = r.torque_j;
    power[m] = r.power_dissipated;
    xi_out[m] = xi;
    sliding[m] = r.sliding ? 1.0 : 0.0;
    overlap[m] = (ri + rj - dist) / (2.0 * std::min(ri, rj));
  }
}
}  // namespace detail

/// The kernel: Luding's law over the listed pairs [k_begin, k_end) of s.neighbours (their
/// springs updated), the forces added into `out`, the touching pairs' indices left in
/// touching_out[0, contacts), and with Record every touching pair appended to `record`.
template <bool Record, bool Split>
ContactForces::Tally ContactForces::evaluate_pairs(Scene& s, const LudingParams c,
                                                   std::size_t k_begin, std::size_t k_end,
                                                   std::uint32_t* touching_out,
                                                   const BatchOut batch, const Out out,
                                                   PairForces* record) {
  // c and out by value: held in registers, not reloaded after each store through fx (which
  // might alias a double of the caller's).
  const Particles& p = s.particles;
  NeighbourList& nl = s.neighbours;
  const Box box = s.box;
  const double dt = s.dt;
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
  double* __restrict fx = out.fx;
  double* __restrict fy = out.fy;
  double* __restrict torque = out.torque;
  std::uint32_t* __restrict touching = touching_out;
  // Pass 1 (touching_pairs.hpp), branch-free over every listed pair: which pairs touch (their
  // indices, in order, into touching), and the spring of every open pair forgotten. Pass 2a
  // (luding_batch) evaluates the law for the touching pairs only, vectorised; pass 2b adds their
  // forces to the grains, in the same order. The same arithmetic as one loop with a branch,
  // without the mispredicted branch; the split into 2a and 2b, with AVX-512, measured 14.0 ->
  // 11.8 ns per particle-step at N = 1068 (densus_bench --replay; with AVX2 or the baseline,
  // about 5 % slower than one fused loop: their gathers do not pay).
  const double lx = box.lx;
  const detail::TouchingPairs pass1 =
      detail::find_touching(k_begin, k_end, first, second, x, y, nl.reach_squared(p), lx, history,
                            touching);
  const std::size_t n_contacts = pass1.count;
  const double released = pass1.released;  // sum of xi^2 of the springs forgotten here
  double power = 0.5 * c.kt * released / dt, worst = 0.0;
  detail::luding_batch(c, dt, lx, n_contacts, touching, first, second, x, y, vx, vy, omega,
                       radius, history, batch.fx, batch.fy, batch.torque_i, batch.torque_j,
                       batch.power, batch.xi, batch.sliding, batch.overlap);
  // Pass 2b: the springs and forces of the touching pairs stored, in touching order.
  std::size_t n_sliding = 0, n_bulk = 0;
  for (std::size_t m = 0; m < n_contacts; ++m) {
    const std::uint32_t k = touching[m];
    const std::uint32_t i = first[k], j = second[k];
    history[k] = batch.xi[m];
    const double rfx = batch.fx[m], rfy = batch.fy[m];
    fx[i] += rfx;
    fy[i] += rfy;
    if (!Split || j < out.own_end) {  // with Split, almost always: j is near i
      fx[j] -= rfx;
      fy[j] -= rfy;
      torque[i] += batch.torque_i[m];
      torque[j] += batch.torque_j[m];
    } else {
      torque[i] += batch.torque_i[m];
      out.far->push_back({j, -rfx, -rfy, batch.torque_j[m]});
    }
    power += batch.power[m];
    n_sliding += batch.sliding[m] != 0.0;
    n_bulk += (kind[i] == Kind::bulk && kind[j] == Kind::bulk);
    worst = std::max(worst, batch.overlap[m]);
    if constexpr (Record) {
      record->i.push_back(i);
      record->j.push_back(j);
      record->fx.push_back(rfx);
      record->fy.push_back(rfy);
      record->sliding.push_back(batch.sliding[m] != 0.0);
    }
  }
  return {power, worst, n_contacts, n_sliding, n_bulk};
}

namespace {
template <class T>
void append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}
}  // namespace

template <bool Record>
double ContactForces::evaluate(Scene& s) {
  Forces& f = s.forces;
  s.neighbours.reach_squared(s.particles);  // filled here, before the chunks read it
  const NeighbourList& nl = s.neighbours;
  const std::size_t n_pairs = nl.size(), n = s.particles.size();
  touching_.resize(n_pairs);
  std::uint32_t* touching = touching_.data();
  batch_.resize(n_pairs);
  // Chunk c's output starts at its first pair, as its touching list does.
  auto batch_from = [this](std::size_t k) {
    Batch& b = batch_;
    return BatchOut{b.fx.data() + k,       b.fy.data() + k,    b.torque_i.data() + k,
                    b.torque_j.data() + k, b.power.data() + k, b.xi.data() + k,
                    b.sliding.data() + k,  b.overlap.data() + k};
  };
  const int count = threads_.for_particles(n);
  Tally sum;
  if (count <= 1) {
    const Out out{f.fx.data(), f.fy.data(), f.torque.data()};
    sum = evaluate_pairs<Record, false>(s, params_, 0, n_pairs, touching, batch_from(0), out,
                                        &pairs_);
  } else {
    // Chunk c: the rows of the grains [grain[c], grain[c+1]), which are the pairs
    // [pair[c], pair[c+1]); cut at the row of pair c n_pairs / count.
    const std::size_t t = static_cast<std::size_t>(count);
    std::vector<std::size_t> grain(t + 1, n), pair(t + 1, n_pairs);
    grain[0] = pair[0] = 0;
    for (std::size_t c = 1; c < t; ++c) {
      const std::size_t k = chunk_begin(n_pairs, count, static_cast<int>(c));
      grain[c] = k < n_pairs ? std::max<std::size_t>(nl.first[k], grain[c - 1]) : n;
      pair[c] = static_cast<std::size_t>(
          std::lower_bound(nl.first.begin(), nl.first.end(), grain[c]) - nl.first.begin());
    }
    chunks_.resize(t);
#pragma omp parallel num_threads(count)
    {
#pragma omp for schedule(static, 1)
      for (std::size_t c = 0; c < t; ++c) {
        Chunk& chunk = chunks_[c];
        chunk.far.clear();
        chunk.pairs.clear();
        const Out out{f.fx.data(), f.fy.data(), f.torque.data(), grain[c + 1], &chunk.far};
        chunk.tally = evaluate_pairs<Record, true>(s, params_, pair[c], pair[c + 1],
                                                   touching + pair[c], batch_from(pair[c]),
                                                   out,
                                                   c == 0 ? &pairs_ : &chunk.pairs);
      }
      // The owner of each grain adds the far forces on it, chunks in order: iteration d runs on
      // thread d (schedule(static, 1) from d = 0), which evaluated chunk d and holds its grains'
      // forces in its cache. Chunk 0 has no far forces from before it.
#pragma omp for schedule(static, 1)
      for (std::size_t d = 0; d < t; ++d)
        for (std::size_t c = 0; c < d; ++c)
          for (const FarForce& e : chunks_[c].far)
            if (e.j >= grain[d] && e.j < grain[d + 1]) {
              f.fx[e.j] += e.fx;
              f.fy[e.j] += e.fy;
              f.torque[e.j] += e.torque;
            }
    }
    sum = chunks_[0].tally;
    for (std::size_t c = 1; c < t; ++c) {
      const Tally& part = chunks_[c].tally;
      sum.power += part.power;
      sum.worst = std::max(sum.worst, part.worst);
      sum.contacts += part.contacts;
      sum.sliding += part.sliding;
      sum.bulk += part.bulk;
      if constexpr (Record) {
        const PairForces& from = chunks_[c].pairs;
        append(pairs_.i, from.i);
        append(pairs_.j, from.j);
        append(pairs_.fx, from.fx);
        append(pairs_.fy, from.fy);
        append(pairs_.sliding, from.sliding);
      }
    }
  }
  contacts = sum.contacts;
  sliding = sum.sliding;
  bulk_contacts = sum.bulk;
  max_relative_overlap = sum.worst;
  return sum.power;
}

double contact_elastic_energy(const Scene& s, const LudingParams& c) {
  const Particles& p = s.particles;
  const NeighbourList& nl = s.neighbours;
  double e = 0.0;
  for (std::size_t k = 0; k < nl.size(); ++k) {
    const std::uint32_t i = nl.first[k], j = nl.second[k];
    const double dx = s.box.wrap_dx(p.x[i] - p.x[j]), dy = p.y[i] - p.y[j];
    const double overlap = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy);
    if (overlap > 0.0)
      e += 0.5 * c.kn * overlap * overlap + 0.5 * c.kt * nl.history[k] * nl.history[k];
  }
  return e;
}

}  // namespace densus
