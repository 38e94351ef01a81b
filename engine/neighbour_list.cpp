#include "engine/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "engine/simd.hpp"
#include "engine/threads.hpp"

namespace densus {

namespace {
bool listable(const Particles& p, std::size_t i, std::size_t j) {
  return p.kind[i] == Kind::bulk || p.kind[j] == Kind::bulk;
}

/// True when a grain of [begin, end) has moved more than sqrt(limit2) from (x0, y0).
/// Almost always false: a branch-free scan that GCC vectorises (__restrict pointers,
/// Box::wrap_dx as a select of the shift, the tests counted in an integer: GCC vectorises
/// neither an OR nor a max of doubles here, and a sum of doubles only lane by lane, since it
/// keeps their order), with an exit only between blocks.
DENSUS_SIMD_CLONES
bool moved_beyond(std::size_t begin, std::size_t end, double limit2, double lx,
                  const double* __restrict x, const double* __restrict y,
                  const double* __restrict x0, const double* __restrict y0) {
  const double half = 0.5 * lx;
  constexpr std::size_t block = 256;
  for (std::size_t b = begin; b < end; b += block) {
    const std::size_t e = std::min(end, b + block);
    std::int64_t moved = 0;
    for (std::size_t i = b; i < e; ++i) {
      const double d = x[i] - x0[i];
      double shift = 0.0;
      if (d > half) shift = lx;
      if (d < -half) shift = -lx;
      const double dx = d - shift, dy = y[i] - y0[i];
      moved += dx * dx + dy * dy > limit2;
    }
    if (moved > 0) return true;
  }
  return false;
}
}  // namespace

bool NeighbourList::needs_rebuild(const Particles& p, const Box& box, int threads) const {
  if (x_built_.size() != p.size()) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  const std::size_t n = p.size();
  const double *x = p.x.data(), *y = p.y.data(), *x0 = x_built_.data(), *y0 = y_built_.data();
  if (threads <= 1) return moved_beyond(0, n, limit2, box.lx, x, y, x0, y0);
  bool moved = false;
#pragma omp parallel for num_threads(threads) schedule(static, 1) reduction(|| : moved)
  for (int c = 0; c < threads; ++c)
    moved = moved_beyond(chunk_begin(n, threads, c), chunk_begin(n, threads, c + 1), limit2,
                         box.lx, x, y, x0, y0) || moved;
  return moved;
}

namespace {
/// The cells of a build, and the list it replaces (rows of the old pairs by first grain).
struct BuildInput {
  const Particles& p;
  Box box;
  double range, skin;
  int ncx, ncy;
  const std::uint32_t *cell_of, *cell_start, *cell_grains;
  const std::uint32_t *old_row, *old_second;
  const double* old_history;
};

/// Appends the rows of the grains [begin, end) to (first, second, history): every listable
/// j > i closer than the cut, ascending, its spring carried over from the old list. (A
/// branch-free version of the candidate loop ran more instructions and ~25 % slower at
/// N = 1000.)
void add_rows(const BuildInput& in, std::size_t begin, std::size_t end,
              std::vector<std::uint32_t>& first, std::vector<std::uint32_t>& second,
              std::vector<double>& history, std::vector<std::uint32_t>& row) {
  const Particles& p = in.p;
  const int ncx = in.ncx, ncy = in.ncy;
  for (std::size_t i = begin; i < end; ++i) {
    const int cx = static_cast<int>(in.cell_of[i] % ncx);
    const int cy = static_cast<int>(in.cell_of[i] / ncx);
    row.clear();
    for (int oy = -1; oy <= 1; ++oy) {
      const int yy = cy + oy;
      if (yy < 0 || yy >= ncy) continue;
      for (int ox = (ncx == 1 ? 0 : -1); ox <= (ncx == 1 ? 0 : 1); ++ox) {
        const int xx = (cx + ox + ncx) % ncx;
        const std::size_t c = static_cast<std::size_t>(yy) * ncx + xx;
        for (std::uint32_t k = in.cell_start[c]; k < in.cell_start[c + 1]; ++k) {
          const std::uint32_t j = in.cell_grains[k];
          if (j <= i || !listable(p, i, j)) continue;
          const double dx = in.box.wrap_dx(p.x[i] - p.x[j]), dy = p.y[i] - p.y[j];
          const double cut = p.radius[i] + p.radius[j] + in.range + in.skin;
          if (dx * dx + dy * dy < cut * cut) row.push_back(j);
        }
      }
    }
    std::sort(row.begin(), row.end());
    for (std::uint32_t j : row) {
      double xi = 0.0;
      for (std::uint32_t k = in.old_row[i]; k < in.old_row[i + 1]; ++k)
        if (in.old_second[k] == j) { xi = in.old_history[k]; break; }
      first.push_back(static_cast<std::uint32_t>(i));
      second.push_back(j);
      history.push_back(xi);
    }
  }
}
}  // namespace

void NeighbourList::build(const Particles& p, const Box& box, int threads) {
  const std::size_t n = p.size();
  double rmax = 0.0, ymin = 1e300, ymax = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, p.radius[i]);
    ymin = std::min(ymin, p.y[i]);
    ymax = std::max(ymax, p.y[i]);
  }
  // Cells no smaller than the largest listed centre distance; fewer than 3 columns would
  // make the periodic stencil visit a column twice, so then use a single column.
  const double reach = 2.0 * rmax + range_ + skin_;
  int ncx = static_cast<int>(box.lx / reach);
  if (ncx < 3) ncx = 1;
  const int ncy = static_cast<int>((ymax - ymin) / reach) + 1;
  const double cell_w = box.lx / ncx;

  // Counting sort of the grains by cell.
  std::vector<std::uint32_t> cell_of(n);
  cell_start_.assign(static_cast<std::size_t>(ncx) * ncy + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    int cx = std::min(static_cast<int>(box.fold_x(p.x[i]) / cell_w), ncx - 1);
    int cy = std::min(static_cast<int>((p.y[i] - ymin) / reach), ncy - 1);
    cell_of[i] = static_cast<std::uint32_t>(cy * ncx + cx);
    ++cell_start_[cell_of[i] + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_grains_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_grains_[fill[cell_of[i]]++] = i;
  }

  // Keep the old list to carry the history over.
  std::vector<std::uint32_t> old_row(n + 1, 0), old_second = std::move(second);
  std::vector<double> old_history = std::move(history);
  for (std::uint32_t i : first) ++old_row[i + 1];
  for (std::size_t i = 0; i < n; ++i) old_row[i + 1] += old_row[i];

  const BuildInput in{p, box, range_, skin_, ncx, ncy, cell_of.data(), cell_start_.data(),
                      cell_grains_.data(), old_row.data(), old_second.data(),
                      old_history.data()};
  first.clear();
  second.clear();
  history.clear();
  reach_squared_.clear();  // recomputed from the radii on first use
  if (threads <= 1) {
    std::vector<std::uint32_t> row;
    add_rows(in, 0, n, first, second, history, row);
  } else {
    // Each chunk of grains builds its rows apart; the rows are then laid end to end in chunk
    // order: the same list as one thread builds.
    const std::size_t t = static_cast<std::size_t>(threads);
    chunk_rows_.resize(t);
    std::vector<std::size_t> offset(t + 1, 0);
#pragma omp parallel num_threads(threads)
    {
#pragma omp for schedule(static, 1)
      for (std::size_t c = 0; c < t; ++c) {
        ChunkRows& r = chunk_rows_[c];
        r.first.clear();
        r.second.clear();
        r.history.clear();
        const int k = static_cast<int>(c);
        add_rows(in, chunk_begin(n, threads, k), chunk_begin(n, threads, k + 1), r.first,
                 r.second, r.history, r.row);
      }
#pragma omp single
      {
        for (std::size_t c = 0; c < t; ++c) offset[c + 1] = offset[c] + chunk_rows_[c].first.size();
        first.resize(offset[t]);
        second.resize(offset[t]);
        history.resize(offset[t]);
      }
#pragma omp for schedule(static, 1)
      for (std::size_t c = 0; c < t; ++c) {
        const ChunkRows& r = chunk_rows_[c];
        std::copy(r.first.begin(), r.first.end(), first.begin() + offset[c]);
        std::copy(r.second.begin(), r.second.end(), second.begin() + offset[c]);
        std::copy(r.history.begin(), r.history.end(), history.begin() + offset[c]);
      }
    }
  }
  x_built_ = p.x;
  y_built_ = p.y;
  ++builds_;
}

void NeighbourList::restore(std::vector<std::uint32_t> first_, std::vector<std::uint32_t> second_,
                            std::vector<double> history_, std::vector<double> x_built,
                            std::vector<double> y_built, std::size_t builds) {
  first = std::move(first_);
  second = std::move(second_);
  history = std::move(history_);
  x_built_ = std::move(x_built);
  y_built_ = std::move(y_built);
  builds_ = builds;
  reach_squared_.clear();  // recomputed from the radii on first use
}

const double* NeighbourList::reach_squared(const Particles& p) {
  if (reach_squared_.size() != first.size()) {
    reach_squared_.resize(first.size());
    for (std::size_t k = 0; k < first.size(); ++k) {
      const double reach = p.radius[first[k]] + p.radius[second[k]];
      reach_squared_[k] = reach * reach;
    }
  }
  return reach_squared_.data();
}

void NeighbourList::renumber(const std::vector<std::uint32_t>& new_index) {
  // Each pair as (low, high) in the new numbering, packed in one key, sorted into row order.
  const std::size_t m = first.size();
  std::vector<std::uint64_t> key(m);
  std::vector<std::uint32_t> by_key(m);
  for (std::size_t k = 0; k < m; ++k) {
    const std::uint64_t a = new_index[first[k]], b = new_index[second[k]];
    key[k] = a < b ? (a << 32 | b) : (b << 32 | a);
    by_key[k] = static_cast<std::uint32_t>(k);
  }
  std::sort(by_key.begin(), by_key.end(),
            [&](std::uint32_t u, std::uint32_t v) { return key[u] < key[v]; });
  const std::vector<double> old_history = std::move(history);
  history.resize(m);
  reach_squared_.clear();  // recomputed from the radii on first use
  for (std::size_t q = 0; q < m; ++q) {
    const std::uint32_t k = by_key[q];
    first[q] = static_cast<std::uint32_t>(key[k] >> 32);
    second[q] = static_cast<std::uint32_t>(key[k] & 0xffffffffu);
    history[q] = old_history[k];
  }
  for (std::vector<double>* v : {&x_built_, &y_built_}) {
    if (v->size() != new_index.size()) continue;  // never built: nothing to follow
    const std::vector<double> old = *v;
    for (std::size_t i = 0; i < old.size(); ++i) (*v)[new_index[i]] = old[i];
  }
}

std::vector<std::uint32_t> spatial_order(const Particles& p, const Box& box, double cell) {
  const std::size_t b = p.bulk_begin, e = p.bulk_end;
  if (b == e) return {};
  double ymin = 1e300, ymax = -1e300;
  for (std::size_t i = b; i < e; ++i) {
    ymin = std::min(ymin, p.y[i]);
    ymax = std::max(ymax, p.y[i]);
  }
  const std::size_t ncx = std::max<std::size_t>(1, static_cast<std::size_t>(box.lx / cell));
  const std::size_t ncy = static_cast<std::size_t>((ymax - ymin) / cell) + 1;
  const double cell_w = box.lx / static_cast<double>(ncx);  // equal columns, as in build()
  const bool x_major = box.lx >= ymax - ymin;
  std::vector<std::uint32_t> key(e - b), start((ncx * ncy) + 1, 0);
  for (std::size_t i = b; i < e; ++i) {
    const std::size_t cx = std::min(static_cast<std::size_t>(box.fold_x(p.x[i]) / cell_w), ncx - 1);
    const std::size_t cy = std::min(static_cast<std::size_t>((p.y[i] - ymin) / cell), ncy - 1);
    key[i - b] = static_cast<std::uint32_t>(x_major ? cx * ncy + cy : cy * ncx + cx);
    ++start[key[i - b] + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::uint32_t> order(e - b);
  for (std::size_t i = b; i < e; ++i) order[start[key[i - b]]++] = static_cast<std::uint32_t>(i);
  return order;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Particles& p,
                                                                       const Box& box,
                                                                       double reach_gap) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      if (!listable(p, i, j)) continue;
      const double dx = box.wrap_dx(p.x[i] - p.x[j]), dy = p.y[i] - p.y[j];
      const double cut = p.radius[i] + p.radius[j] + reach_gap;
      if (dx * dx + dy * dy < cut * cut) pairs.emplace_back(i, j);
    }
  return pairs;
}

}  // namespace densus
