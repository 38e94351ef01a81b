// densus_bench: cost of steady dry shear (mu_p = 0.4, kn = 1e4, dt = t_c/50, I = 0.1), single
// thread. One machine-readable line per size:
//   N=<particles> ns_per_particle_step=<median> contacts_per_particle=<z> runs=<k> ...
// ns_per_particle_step is wall-clock; cpu_ns_per_particle_step (median of the same runs) is the
// process CPU time, steadier on a loaded machine.
// The packing is prepared once per size; each timed run shears it for `steps` steps.
//
// Every size measures the same steady state: the cell keeps the height of the N = 1000 square
// cell (~33 d) and grows along x (aspect = 1000/N), and the timing starts after 3 strains.
// Shear started on the jammed packing dilates it (z falls to ~0.3 near strain 1), then the cell
// recompacts to its steady density by strain ~2.5. How long that takes grows with the height:
// a square N = 4000 cell (65 d) was still dilating after 2 strains (z = 0.24 after the old
// 1-strain warm-up). At a fixed height the wall grains are also the same fraction of N.
// phi (bulk area / (L_x gap)) and contacts_per_particle (2 contacts / N, mean over the timed
// runs) show that the states agree.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <vector>

#include "engine/contact_forces.hpp"
#include "engine/preparation.hpp"
#include "engine/units.hpp"

int main(int argc, char** argv) {
  using namespace densus;
  std::vector<std::size_t> sizes = {1000, 4000, 16000};
  int runs = 3;
  long particle_steps = 40'000'000;  // per timed run
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg.rfind("--sizes=", 0) == 0) {
      sizes.clear();
      for (const char* c = arg.c_str() + 8; *c;) {
        char* end;
        sizes.push_back(std::strtoul(c, &end, 10));
        c = *end ? end + 1 : end;
      }
    } else if (arg.rfind("--runs=", 0) == 0) {
      runs = std::atoi(arg.c_str() + 7);
    } else if (arg.rfind("--particle-steps=", 0) == 0) {
      particle_steps = std::atol(arg.c_str() + 17);
    } else {
      std::fprintf(stderr, "usage: densus_bench [--sizes=1000,4000] [--runs=3] "
                           "[--particle-steps=4e7]\n");
      return 2;
    }
  }
  const LudingParams contact = luding_from_restitution(1e4, 0.9, 0.4);
  for (std::size_t n : sizes) {
    CellParams cell;
    cell.n_grains = n;
    cell.aspect = 1000.0 / static_cast<double>(n);  // the height of the N = 1000 square cell
    Scene s = make_shear_cell(cell);
    s.dt = contact_limited_dt(contact, cell.d_min, 1.0 / 50);
    StepPipeline pipeline;
    pipeline.add(std::make_unique<ContactForces>(contact));
    CompressParams loose;  // a bench needs a packing, not a perfectly relaxed one
    loose.ke_per_grain = 1e-4;
    loose.load_tolerance = 0.05;
    compress_to_jammed(s, pipeline, loose);
    start_shear(s, pipeline, 0.1);
    // Leave the start-up transient (dilation, then recompaction; see the top of the file).
    while (s.strain < 3.0) advance(s, pipeline);
    const long steps = std::max<long>(1000, particle_steps / static_cast<long>(s.particles.size()));
    std::vector<double> ns, cpu_ns;
    std::size_t contacts = 0;
    double gap_sum = 0.0;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      for (long k = 0; k < steps; ++k) {
        advance(s, pipeline);
        contacts += pipeline.find<ContactForces>()->contacts;
        gap_sum += s.walls.gap();
      }
      const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu_sec = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      ns.push_back(sec * 1e9 / (static_cast<double>(steps) * s.particles.size()));
      cpu_ns.push_back(cpu_sec * 1e9 / (static_cast<double>(steps) * s.particles.size()));
    }
    const double samples = static_cast<double>(steps) * runs;
    const double z = 2.0 * static_cast<double>(contacts) / (samples * s.particles.size());
    double bulk_area = 0.0;
    for (std::size_t i = s.particles.bulk_begin; i < s.particles.bulk_end; ++i)
      bulk_area += pi * s.particles.radius[i] * s.particles.radius[i];
    const double phi = bulk_area / (s.box.lx * gap_sum / samples);
    std::sort(ns.begin(), ns.end());
    std::sort(cpu_ns.begin(), cpu_ns.end());
    std::printf("N=%zu ns_per_particle_step=%.3f contacts_per_particle=%.3f runs=%d min=%.3f max=%.3f "
                "steps=%ld neighbours_per_particle=%.3f cpu_ns_per_particle_step=%.3f phi=%.4f "
                "gap=%.2f lx=%.2f\n",
                s.particles.size(), ns[ns.size() / 2], z, runs, ns.front(), ns.back(), steps,
                static_cast<double>(s.neighbours.size()) / s.particles.size(),
                cpu_ns[cpu_ns.size() / 2], phi, gap_sum / samples, s.box.lx);
    std::fflush(stdout);
  }
}
