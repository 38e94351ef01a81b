// densus_bench: cost of steady dry shear (mu_p = 0.4, kn = 1e4, dt = t_c/50, I = 0.1). One
// machine-readable line per size and thread count:
//   N=<particles> threads=<k> ns_per_particle_step=<median> contacts_per_particle=<z> runs=<r> ...
// and, on a row of k > 1 threads, speedup=<median with 1 thread / median with k> of the same
// size (its runs alternate with the 1-thread runs, so both see the same load).
// ns_per_particle_step is wall-clock; cpu_ns_per_particle_step (median of the same runs) is the
// process CPU time, all threads summed, steadier on a loaded machine.
// Default: sizes 1000, 4000, 16000, 64000 on one thread, and 64000 also on 2 threads
// (--threaded-sizes, --threads), then one line "dense ..." (dense_row: the N = 1000 cell at
// I = 0.01, dry and with the fluid, wet_over_dry); a few minutes on 2 cores. Lines starting
// with # are comments (the load averages before and after: on a shared machine, a load near the
// core count means another job is competing and the threaded rows are not to be trusted).
//
// Every size measures the same steady state: the cell keeps the height of the N = 1000 square
// cell (~33 d) and grows along x (aspect = 1000/N), and the timing starts after 3 strains.
// Shear started on the jammed packing dilates it (z falls to ~0.3 near strain 1), then the cell
// recompacts to its steady density by strain ~2.5. How long that takes grows with the height:
// a square N = 4000 cell (65 d) was still dilating after 2 strains (z = 0.24 after the old
// 1-strain warm-up). At a fixed height the wall grains are also the same fraction of N.
// A size that is a multiple of 1000 is the steady N = 1000 cell repeated along x (grains, wall
// grains and contact springs copied: the same steady state, without preparing and shearing a
// large cell for 3 strains: minutes at N = 64000), then sheared for `tile_strain` so that the
// copies decorrelate (the rebuild rate depends on the largest displacement among all grains)
// and the spatial sort renumbers the grains; other sizes are prepared as N = 1000 is.
// phi (bulk area / (L_x gap)) and contacts_per_particle (2 contacts / N, mean over the timed
// runs) show that the states agree, to the fluctuations of the smaller cells: in the N = 1000
// cell z swings between 0.3 and 0.8 from one 0.05-strain window to the next.
#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/contact_forces.hpp"
#include "engine/fluid_coupling.hpp"
#include "engine/io/checkpoint.hpp"
#include "engine/lubrication.hpp"
#include "engine/preparation.hpp"
#include "engine/rng.hpp"
#include "engine/units.hpp"

namespace {
using namespace densus;

std::vector<std::size_t> parse_sizes(const char* c) {
  std::vector<std::size_t> out;
  while (*c) {
    char* end;
    out.push_back(std::strtoul(c, &end, 10));
    c = *end ? end + 1 : end;
  }
  return out;
}

/// The steady dry shear cell of n grains: prepared, then sheared for 3 strains at I = shear_rate.
Scene prepared_cell(std::size_t n, const LudingParams& contact, const Threads& threads,
                    double shear_rate = 0.1) {
  CellParams cell;
  cell.n_grains = n;
  cell.aspect = 1000.0 / static_cast<double>(n);  // the height of the N = 1000 square cell
  Scene s = make_shear_cell(cell);
  s.dt = contact_limited_dt(contact, cell.d_min, 1.0 / 50);
  StepPipeline pipeline;
  pipeline.set_threads(threads);
  pipeline.add(std::make_unique<ContactForces>(contact));
  CompressParams loose;  // a bench needs a packing, not a perfectly relaxed one
  loose.ke_per_grain = 1e-4;
  loose.load_tolerance = 0.05;
  compress_to_jammed(s, pipeline, loose);
  start_shear(s, pipeline, shear_rate);
  // Leave the start-up transient (dilation, then recompaction; see the top of the file).
  while (s.strain < 3.0) advance(s, pipeline);
  return s;
}

/// `s` repeated `copies` times along x: layout bottom wall, bulk, top wall (each copy by copy),
/// the bulk velocities of copies 1, 2, ... nudged (below),
/// the walls as bodies at x = 0 whose offsets are the grains' current positions, and the
/// contact springs of the new list and the forces taken from what they copy, so that the next
/// step continues the copies exactly (a compute_forces here would advance the springs again).
Scene tiled(const Scene& s, std::size_t copies) {
  const Particles& p = s.particles;
  const std::size_t nb = p.bulk_begin, nm = p.bulk_end - p.bulk_begin, nt = p.size() - p.bulk_end;
  auto index = [&](std::size_t c, std::size_t i) {  // the new index of grain i in copy c
    if (i < p.bulk_begin) return c * nb + i;
    if (i < p.bulk_end) return copies * nb + c * nm + (i - p.bulk_begin);
    return copies * (nb + nm) + c * nt + (i - p.bulk_end);
  };
  Scene t;
  t.box.lx = s.box.lx * static_cast<double>(copies);
  t.dt = s.dt;
  t.time = s.time;
  t.step = s.step;
  t.strain = s.strain;
  Particles& q = t.particles;
  q.resize(copies * p.size());
  q.bulk_begin = copies * nb;
  q.bulk_end = copies * (nb + nm);
  std::vector<std::size_t> original(q.size());
  Rng rng(17);
  for (std::size_t c = 0; c < copies; ++c)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::size_t k = index(c, i);
      original[k] = i;
      // Velocities nudged by 10^-4 (relative), so that chaos parts the copies sooner than from
      // round-off alone (measured on z: from round-off, the copies part visibly ~0.3 strain
      // after the tiling and are independent by ~0.4; tile_strain = 0.5 by default).
      const double nudge = c == 0 ? 1.0 : 1.0 + 1e-4 * rng.uniform(-1.0, 1.0);
      q.x[k] = p.x[i] + s.box.lx * static_cast<double>(c);
      q.y[k] = p.y[i];
      q.vx[k] = p.vx[i] * nudge;
      q.vy[k] = p.vy[i] * nudge;
      q.omega[k] = p.omega[i];
      q.radius[k] = p.radius[i];
      q.mass[k] = p.mass[i];
      q.inv_mass[k] = p.inv_mass[i];
      q.inv_inertia[k] = p.inv_inertia[i];
      q.kind[k] = p.kind[i];
    }
  t.forces.resize(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    t.forces.fx[k] = s.forces.fx[original[k]];
    t.forces.fy[k] = s.forces.fy[original[k]];
    t.forces.torque[k] = s.forces.torque[original[k]];
  }
  t.walls = s.walls;
  for (auto [from, to] :
       {std::pair{&s.walls.bottom, &t.walls.bottom}, std::pair{&s.walls.top, &t.walls.top}}) {
    to->grains.clear();
    to->x_offset.clear();
    to->y_offset.clear();
    for (std::size_t c = 0; c < copies; ++c)
      for (std::size_t k = 0; k < from->grains.size(); ++k) {
        const std::size_t i = from->grains[k];
        to->grains.push_back(static_cast<std::uint32_t>(index(c, i)));
        to->x_offset.push_back(q.x[index(c, i)]);
        to->y_offset.push_back(from->y_offset[k]);
      }
    to->x = 0.0;
    to->mass = from->mass * static_cast<double>(copies);
    to->fx = from->fx * static_cast<double>(copies);
    to->fy = from->fy * static_cast<double>(copies);
  }
  t.neighbours = NeighbourList(s.neighbours.skin());
  t.neighbours.build(q, t.box);
  // A listed pair copies a pair of the old list (the old list holds every touching pair).
  std::unordered_map<std::uint64_t, double> spring;
  const NeighbourList& old = s.neighbours;
  for (std::size_t k = 0; k < old.size(); ++k)
    spring[std::uint64_t{old.first[k]} << 32 | old.second[k]] = old.history[k];
  NeighbourList& nl = t.neighbours;
  for (std::size_t k = 0; k < nl.size(); ++k) {
    const std::uint64_t a = original[nl.first[k]], b = original[nl.second[k]];
    const auto it = spring.find(a < b ? a << 32 | b : b << 32 | a);
    nl.history[k] = it == spring.end() ? 0.0 : it->second;  // xi is symmetric in i, j
  }
  return t;
}

/// The load averages (1, 5, 15 min) as "#"-line text: a shared machine's other jobs show here.
void print_load(const char* when) {
  double a = -1, b = -1, c = -1;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf %lf %lf", &a, &b, &c) != 3) a = b = c = -1;
    std::fclose(f);
  }
  std::printf("# load average %s: %.2f %.2f %.2f\n", when, a, b, c);
  std::fflush(stdout);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Wall-clock and CPU ns per particle-step of each timed run.
struct Timing {
  std::vector<double> ns, cpu_ns;
};
}  // namespace

/// What timed segments from one state measured: ns per particle-step of each (wall-clock), and
/// the means of the touching pairs and listed pairs a grain, the rebuilds of the last segment
/// and a hash of the grains after the first.
struct Segments {
  std::vector<double> ns;
  double contacts_per_particle = 0.0, neighbours_per_particle = 0.0;
  std::size_t builds = 0;
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a of positions and velocities
};

/// `repeats` segments of `steps` steps, each from `start`, dry or (viscosity > 0) with drag,
/// Archimedes and the campaigns' fluid profile (a solve every 200 steps, memory 10^4), which
/// starts afresh in each segment, and with `lubrication` the films of the same viscosity.
Segments time_segments(const Scene& start, const LudingParams& contact, long steps, int repeats,
                       double viscosity, bool lubrication = false, int profile_every = 200) {
  Segments out;
  const double np = static_cast<double>(start.particles.size());
  std::size_t contacts = 0, pairs = 0;
  for (int r = 0; r < repeats; ++r) {
    Scene s = start;
    StepPipeline pipeline;
    pipeline.add(std::make_unique<ContactForces>(contact));
    if (viscosity > 0.0) {
      FluidParams fluid;
      fluid.viscosity = viscosity;
      fluid.profile_every = profile_every;
      fluid.profile_memory = 10000;
      DragParams drag;
      drag.viscosity = viscosity;
      pipeline.fluid = make_fluid_coupling(fluid, drag, s);
      if (lubrication) {
        LubricationParams films;
        films.viscosity = viscosity;
        pipeline.lubrication = std::make_unique<Lubrication>(films);
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) {
      advance(s, pipeline);
      contacts += pipeline.find<ContactForces>()->contacts;
      pairs += s.neighbours.size();
    }
    out.builds = s.neighbours.builds() - start.neighbours.builds();
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.ns.push_back(1e9 * sec / (static_cast<double>(steps) * np));
    if (r == 0)
      for (const auto* v : {&s.particles.x, &s.particles.y, &s.particles.vx, &s.particles.vy})
        for (double q : *v)
          out.hash = (out.hash ^ std::bit_cast<std::uint64_t>(q)) * 1099511628211ull;
  }
  const double samples = static_cast<double>(steps) * repeats * np;
  out.contacts_per_particle = 2.0 * static_cast<double>(contacts) / samples;
  out.neighbours_per_particle = static_cast<double>(pairs) / samples;
  return out;
}

/// --replay=FILE: the steady N = 1000 cell read from FILE (prepared and written there first if
/// FILE does not exist), then `repeats` timed segments of particle_steps / N steps, each from
/// that same state. Every segment does the same work, so the fastest is the cost without the
/// machine's noise (other jobs only add time), and two builds compare on one state, which the
/// default mode cannot give them (each build prepares its own, and the cost follows z).
/// state_hash (of the grains after the first segment) tells whether two builds step the same
/// bits.
void replay(const std::string& path, const LudingParams& contact, long particle_steps, int repeats,
            double skin, double viscosity, bool lubrication) {
  Scene start;
  if (std::FILE* f = std::fopen(path.c_str(), "r")) {
    std::fclose(f);
    start = read_checkpoint(path).scene;
  } else {
    start = prepared_cell(1000, contact, Threads{});
    write_checkpoint(path, start, {}, {}, {{"what", "densus_bench --replay state"}});
  }
  if (skin > 0.0) start.neighbours.set_skin(skin);
  const long steps = std::max<long>(1, particle_steps / static_cast<long>(start.particles.size()));
  const Segments t = time_segments(start, contact, steps, repeats, viscosity, lubrication);
  std::printf(
      "replay=%s N=%zu threads=1 ns_per_particle_step_min=%.3f median=%.3f "
      "contacts_per_particle=%.4f neighbours_per_particle=%.3f builds=%zu skin=%.3f "
      "viscosity=%g lubrication=%d steps=%ld "
      "repeats=%d strain=%.3f state_hash=%016llx\n",
      path.c_str(), start.particles.size(), *std::min_element(t.ns.begin(), t.ns.end()),
      median(t.ns), t.contacts_per_particle, t.neighbours_per_particle, t.builds,
      start.neighbours.skin(), viscosity, lubrication ? 1 : 0, steps, repeats, start.strain,
      static_cast<unsigned long long>(t.hash));
}

/// The dense row: the N = 1000 cell sheared dry at I = 0.01 for 3 strains (z ~ 2 contacts a
/// grain, as in the paper tier's low-I points; the I = 0.1 cell above has z ~ 0.5), then timed
/// from that one state dry and with the fluid, the two alternating so that both see the same
/// load. wet_over_dry is the ratio of the medians. The fluid profile is solved every 200 steps
/// there, as in the campaigns; wet_profile_every_step is the same with a solve every step (the
/// engine's default profile), where every grain's deposits go into the profile each step. The
/// fluid's cost does not depend on eta_f,
/// but the state does: at eta_f = 0.1 (I/J = 10) the segments, started from the dry state, went
/// from z = 1.9 to 2.6 and the ratio mixed the fluid's cost with that of more contacts; at
/// eta_f = 10^-3 (I/J = 10^3, an inertial point of Figs. 2-3) both keep the dry state's z.
void dense_row(const LudingParams& contact, long particle_steps, int runs) {
  const double shear_rate = 0.01, viscosity = 1e-3;
  const Scene start = prepared_cell(1000, contact, Threads{}, shear_rate);
  const long steps =
      std::max<long>(1000, particle_steps / static_cast<long>(start.particles.size()));
  Segments dry, wet, wet_every_step;
  for (int r = 0; r < runs; ++r) {
    const Segments d = time_segments(start, contact, steps, 1, 0.0);
    const Segments w = time_segments(start, contact, steps, 1, viscosity);
    const Segments w1 = time_segments(start, contact, steps, 1, viscosity, false, 1);
    dry.ns.push_back(d.ns[0]);
    wet.ns.push_back(w.ns[0]);
    wet_every_step.ns.push_back(w1.ns[0]);
    dry.contacts_per_particle += d.contacts_per_particle / runs;
    wet.contacts_per_particle += w.contacts_per_particle / runs;
  }
  std::printf(
      "dense N=%zu threads=1 inertial_number=%g viscosity=%g dry_ns_per_particle_step=%.3f "
      "wet_ns_per_particle_step=%.3f wet_over_dry=%.3f dry_min=%.3f wet_min=%.3f "
      "contacts_per_particle_dry=%.3f contacts_per_particle_wet=%.3f runs=%d steps=%ld "
      "wet_profile_every_step_ns_per_particle_step=%.3f\n",
      start.particles.size(), shear_rate, viscosity, median(dry.ns), median(wet.ns),
      median(wet.ns) / median(dry.ns), *std::min_element(dry.ns.begin(), dry.ns.end()),
      *std::min_element(wet.ns.begin(), wet.ns.end()), dry.contacts_per_particle,
      wet.contacts_per_particle, runs, steps, median(wet_every_step.ns));
  std::fflush(stdout);
}

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes = {1000, 4000, 16000, 64000}, threaded = {64000};
  int threads = 2;
  // Per timed run or segment; the defaults differ by mode (below).
  std::optional<int> runs_given;
  std::optional<long> particle_steps_given;
  double tile_strain = 0.5;
  bool dense = true, lubrication = false;
  std::string replay_path;
  double skin = 0.0;       // 0: the cell's own (0.15)
  double viscosity = 0.0;  // 0: dry
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg.rfind("--sizes=", 0) == 0) {
      sizes = parse_sizes(arg.c_str() + 8);
    } else if (arg.rfind("--threaded-sizes=", 0) == 0) {
      threaded = parse_sizes(arg.c_str() + 17);
    } else if (arg.rfind("--threads=", 0) == 0) {
      threads = std::atoi(arg.c_str() + 10);
    } else if (arg.rfind("--runs=", 0) == 0) {
      runs_given = std::atoi(arg.c_str() + 7);
    } else if (arg.rfind("--particle-steps=", 0) == 0) {
      particle_steps_given = static_cast<long>(std::strtod(arg.c_str() + 17, nullptr));  // 4e7
    } else if (arg.rfind("--viscosity=", 0) == 0) {
      viscosity = std::atof(arg.c_str() + 12);
    } else if (arg.rfind("--skin=", 0) == 0) {
      skin = std::atof(arg.c_str() + 7);
    } else if (arg.rfind("--replay=", 0) == 0) {
      replay_path = arg.substr(9);
    } else if (arg == "--lubrication") {
      lubrication = true;
    } else if (arg == "--no-dense") {
      dense = false;
    } else if (arg.rfind("--tile-strain=", 0) == 0) {
      tile_strain = std::atof(arg.c_str() + 14);
    } else {
      std::fprintf(stderr,
                   "usage: densus_bench [--sizes=1000,4000,16000,64000] [--threaded-sizes=64000] "
                   "[--threads=2] [--runs=3] [--particle-steps=4e7] [--tile-strain=0.5] "
                   "[--no-dense] "
                   "[--replay=FILE [--skin=0.15] [--viscosity=0 [--lubrication]]]\n"
                   "  every size runs on 1 thread; the threaded sizes also on --threads, with a "
                   "speedup field (--threaded-sizes= for none); then the dense row, dry and "
                   "wet (--no-dense: none)\n"
                   "  --replay=FILE: the N = 1000 cell from FILE (written first if absent), "
                   "--runs segments of --particle-steps each from that state (default 20 of "
                   "1e6), --skin: the neighbour list's skin [d] from the saved state on, "
                   "--viscosity: eta_f > 0 adds drag, Archimedes and the fluid profile (FILE "
                   "may be a densus_run .state.h5), --lubrication: with the films of that "
                   "viscosity too\n");
      return 2;
    }
  }
  const LudingParams contact = luding_from_restitution(1e4, 0.9, 0.4);
  if (!replay_path.empty()) {
    replay(replay_path, contact, particle_steps_given.value_or(1'000'000), runs_given.value_or(20),
           skin, viscosity, lubrication);
    return 0;
  }
  const int runs = runs_given.value_or(3);
  const long particle_steps = particle_steps_given.value_or(40'000'000);
  Threads serial, parallel, warm;
  parallel.count = threads;
  parallel.min_particles = 0;  // the bench measures where threads pay, so never falls back
  // The warm-ups run on the threads where they pay, when some size asks for threads.
  if (!threaded.empty()) warm.count = threads;
  Scene unit;  // the steady N = 1000 cell, prepared when a size needs it
  print_load("before");
  for (std::size_t n : sizes) {
    Scene s;
    if (n % 1000 == 0) {
      if (unit.particles.size() == 0) unit = prepared_cell(1000, contact, warm);
      s = n == 1000 ? unit : tiled(unit, n / 1000);
    } else {
      s = prepared_cell(n, contact, warm);
    }
    StepPipeline pipeline;
    pipeline.add(std::make_unique<ContactForces>(contact));
    pipeline.set_threads(warm);
    for (const double end = s.strain + (n == 1000 ? 0.0 : tile_strain); s.strain < end;)
      advance(s, pipeline);
    std::vector<int> counts = {1};
    if (std::find(threaded.begin(), threaded.end(), n) != threaded.end() && threads > 1)
      counts.push_back(threads);
    const std::size_t np = s.particles.size();
    const long steps = std::max<long>(1000, particle_steps / static_cast<long>(np));
    std::vector<Timing> timing(counts.size());
    std::size_t contacts = 0;
    double gap_sum = 0.0;
    for (int r = 0; r < runs; ++r)
      for (std::size_t t = 0; t < counts.size(); ++t) {
        pipeline.set_threads(counts[t] == 1 ? serial : parallel);
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        for (long k = 0; k < steps; ++k) {
          advance(s, pipeline);
          contacts += pipeline.find<ContactForces>()->contacts;
          gap_sum += s.walls.gap();
        }
        const double sec =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double cpu_sec = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        const double per = 1e9 / (static_cast<double>(steps) * static_cast<double>(np));
        timing[t].ns.push_back(sec * per);
        timing[t].cpu_ns.push_back(cpu_sec * per);
      }
    const double samples = static_cast<double>(steps) * runs * static_cast<double>(counts.size());
    const double z = 2.0 * static_cast<double>(contacts) / (samples * static_cast<double>(np));
    double bulk_area = 0.0;
    for (std::size_t i = s.particles.bulk_begin; i < s.particles.bulk_end; ++i)
      bulk_area += pi * s.particles.radius[i] * s.particles.radius[i];
    const double phi = bulk_area / (s.box.lx * gap_sum / samples);
    for (std::size_t t = 0; t < counts.size(); ++t) {
      const std::vector<double>& ns = timing[t].ns;
      std::printf(
          "N=%zu threads=%d ns_per_particle_step=%.3f contacts_per_particle=%.3f runs=%d "
          "min=%.3f max=%.3f steps=%ld neighbours_per_particle=%.3f "
          "cpu_ns_per_particle_step=%.3f phi=%.4f gap=%.2f lx=%.2f",
          np, counts[t], median(ns), z, runs, *std::min_element(ns.begin(), ns.end()),
          *std::max_element(ns.begin(), ns.end()), steps,
          static_cast<double>(s.neighbours.size()) / static_cast<double>(np),
          median(timing[t].cpu_ns), phi, gap_sum / samples, s.box.lx);
      if (t > 0) std::printf(" speedup=%.3f", median(timing[0].ns) / median(ns));
      std::printf("\n");
    }
    std::fflush(stdout);
  }
  if (dense) dense_row(contact, particle_steps, runs);
  print_load("after");
}
