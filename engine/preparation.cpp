#include "engine/preparation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/units.hpp"

namespace densus {

namespace {
/// One layer of glued grains along the period, centres on the line y (touching on average).
std::vector<std::uint32_t> lay_wall(Particles& p, Rng& rng, const CellParams& c, double lx,
                                    double y, Kind kind) {
  std::vector<double> d;
  double total = 0.0;
  while (total < lx) {
    d.push_back(rng.uniform(c.d_min, c.d_max));
    total += d.back();
  }
  const double scale = lx / total;  // squeeze the layer to fit the period exactly
  std::vector<std::uint32_t> grains;
  double x = 0.0;
  for (double di : d) {
    grains.push_back(static_cast<std::uint32_t>(p.add((x + 0.5 * di) * scale, y, di, kind)));
    x += di;
  }
  return grains;
}
}  // namespace

Scene make_shear_cell(const CellParams& c) {
  if (c.n_grains < 16) throw std::invalid_argument("shear cell: need at least 16 grains");
  if (!(c.d_min > 0.0 && c.d_max >= c.d_min))
    throw std::invalid_argument("shear cell: need 0 < d_min <= d_max");
  if (!(c.aspect > 0.0)) throw std::invalid_argument("shear cell: aspect must be > 0");
  Rng rng(c.seed);
  std::vector<double> d(c.n_grains);
  double area = 0.0;
  for (double& di : d) {
    di = rng.uniform(c.d_min, c.d_max);
    area += pi * di * di / 4.0;
  }
  Scene s;
  s.box.lx = std::sqrt(area / (0.8 * c.aspect));
  const double spacing = c.d_max * 1.1;
  const std::size_t columns = std::max<std::size_t>(1, std::floor(s.box.lx / spacing));
  const std::size_t rows = (c.n_grains + columns - 1) / columns;
  const double dx = s.box.lx / columns;

  Particles& p = s.particles;
  auto bottom = lay_wall(p, rng, c, s.box.lx, 0.0, Kind::bottom_wall);
  const double y0 = c.d_max;
  p.bulk_begin = p.size();
  for (std::size_t k = 0; k < c.n_grains; ++k) {
    const std::size_t row = k / columns, col = k % columns;
    const std::size_t i = p.add((col + 0.5) * dx, y0 + row * spacing, d[k], Kind::bulk);
    p.vx[i] = rng.uniform(-0.1, 0.1);
    p.vy[i] = rng.uniform(-0.1, 0.1);
  }
  p.bulk_end = p.size();
  const double y_top = y0 + (rows - 1) * spacing + c.d_max;
  auto top = lay_wall(p, rng, c, s.box.lx, y_top, Kind::top_wall);

  s.walls.bottom = make_wall(p, std::move(bottom), 0.0, c.wall_mass_factor);
  s.walls.top = make_wall(p, std::move(top), y_top, c.wall_mass_factor);
  s.forces.resize(p.size());
  s.neighbours = NeighbourList(c.skin);
  return s;
}

double compress_to_jammed(Scene& s, StepPipeline& pipeline, const CompressParams& c) {
  s.walls.shear_rate = 0.0;
  s.walls.impose_shear_velocity();
  s.walls.place_grains(s.particles, s.box);
  s.neighbours.build(s.particles, s.box);
  compute_forces(s, pipeline);
  const double t0 = s.time;
  const double load = s.walls.pressure * s.box.lx;
  const double shrink = std::exp(-c.damping_rate * s.dt);
  const std::size_t n_bulk = bulk_count(s);
  Particles& p = s.particles;
  while (s.time - t0 < c.max_time) {
    for (int k = 0; k < 100; ++k) {
      advance(s, pipeline);
      for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) {
        p.vx[i] *= shrink;
        p.vy[i] *= shrink;
        p.omega[i] *= shrink;
      }
      s.walls.top.vy *= shrink;
    }
    const bool calm = kinetic_energy(s) < c.ke_per_grain * n_bulk;
    const bool loaded = std::abs(s.walls.top.fy - load) < c.load_tolerance * load &&
                        std::abs(s.walls.bottom.fy + load) < c.load_tolerance * load;
    if (calm && loaded) return s.time - t0;
  }
  throw std::runtime_error("compression: no jammed packing after t = " +
                           std::to_string(c.max_time) + " (kinetic energy per grain " +
                           std::to_string(kinetic_energy(s) / n_bulk) + ")");
}

void start_shear(Scene& s, StepPipeline& pipeline, double shear_rate) {
  Walls& w = s.walls;
  w.shear_rate = shear_rate;
  w.impose_shear_velocity();
  const double y_mid = 0.5 * (w.bottom.y + w.top.y);
  Particles& p = s.particles;
  for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) {
    p.vx[i] = shear_rate * (p.y[i] - y_mid);
    p.vy[i] = 0.0;
    p.omega[i] = -0.5 * shear_rate;  // rotation of the affine flow u = gamma_dot y
  }
  w.place_grains(p, s.box);
  compute_forces(s, pipeline);
}

bool relax_dilation(Scene& s, StepPipeline& pipeline, double start, double end,
                    const std::function<bool(double)>& poll) {
  if (!pipeline.fluid || !(s.strain < end)) return true;
  if (!pipeline.fluid->follows_dilation()) {  // a resumed phase restored its last step's rate
    pipeline.fluid->set_follow_dilation(true);
    pipeline.fluid->sync_walls(s);
  }
  bool complete = true;
  for (long k = 1; s.strain < end; ++k) {
    advance(s, pipeline);
    if (k % 1000 == 0 && poll && !poll(s.strain - start)) {
      complete = false;
      break;
    }
  }
  pipeline.fluid->set_follow_dilation(false);
  pipeline.fluid->sync_walls(s);
  return complete;
}

}  // namespace densus
