// densus_bench: cost of steady dry shear (mu_p = 0.4, kn = 1e4, dt = t_c/50, I = 0.1), single
// thread. One machine-readable line per size:
//   N=<particles> ns_per_particle_step=<median> contacts_per_particle=<z> runs=<k> ...
// ns_per_particle_step is wall-clock; cpu_ns_per_particle_step (median of the same runs) is the
// process CPU time, steadier on a loaded machine.
// The packing is prepared once per size; each timed run shears it for `steps` steps.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <vector>

#include "engine/contact_forces.hpp"
#include "engine/preparation.hpp"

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
    Scene s = make_shear_cell(cell);
    s.dt = contact_limited_dt(contact, cell.d_min, 1.0 / 50);
    StepPipeline pipeline;
    pipeline.add(std::make_unique<ContactForces>(contact));
    CompressParams loose;  // a bench needs a packing, not a perfectly relaxed one
    loose.ke_per_grain = 1e-4;
    loose.load_tolerance = 0.05;
    compress_to_jammed(s, pipeline, loose);
    start_shear(s, pipeline, 0.1);
    // Leave the start-up transient: one strain, over which the loosely compressed packing
    // dilates to its steady shear density (shorter warm-ups measured a sparser state).
    while (s.strain < 1.0) advance(s, pipeline);
    const long steps = std::max<long>(1000, particle_steps / static_cast<long>(s.particles.size()));
    std::vector<double> ns, cpu_ns;
    double z = 0.0;
    for (int r = 0; r < runs; ++r) {
      std::size_t contacts = 0;
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      for (long k = 0; k < steps; ++k) {
        advance(s, pipeline);
        contacts += pipeline.find<ContactForces>()->contacts;
      }
      const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu_sec = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      ns.push_back(sec * 1e9 / (static_cast<double>(steps) * s.particles.size()));
      cpu_ns.push_back(cpu_sec * 1e9 / (static_cast<double>(steps) * s.particles.size()));
      z = 2.0 * contacts / (static_cast<double>(steps) * s.particles.size());
    }
    std::sort(ns.begin(), ns.end());
    std::sort(cpu_ns.begin(), cpu_ns.end());
    std::printf("N=%zu ns_per_particle_step=%.3f contacts_per_particle=%.3f runs=%d min=%.3f max=%.3f "
                "steps=%ld neighbours_per_particle=%.3f cpu_ns_per_particle_step=%.3f\n",
                s.particles.size(), ns[ns.size() / 2], z, runs, ns.front(), ns.back(), steps,
                static_cast<double>(s.neighbours.size()) / s.particles.size(), cpu_ns[cpu_ns.size() / 2]);
    std::fflush(stdout);
  }
}
