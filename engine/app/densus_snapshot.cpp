// densus_snapshot: a configuration and a velocity profile for the Fig. 1 schematic.
// Usage: densus_snapshot STATE.h5 RESULT.h5 OUTDIR
//   writes OUTDIR/config.tsv (x y radius kind; kind 0 bulk, 1 bottom wall, 2 top wall; y from
//   the bottom wall's line) and OUTDIR/profile.tsv (y u_f: the run's fluid profile when it has
//   one, else the grains' mean velocity profile u_p), units rho = P = d = 1.
#include <cstdio>
#include <exception>
#include <fstream>
#include <stdexcept>
#include <string>

#include "engine/io/checkpoint.hpp"
#include "engine/io/h5.hpp"

int main(int argc, char** argv) {
  using namespace densus;
  if (argc != 4) {
    std::fprintf(stderr, "usage: densus_snapshot STATE.h5 RESULT.h5 OUTDIR\n");
    return 2;
  }
  try {
    const Checkpoint c = read_checkpoint(argv[1]);
    const Particles& p = c.scene.particles;
    const double y0 = c.scene.walls.bottom.y;
    std::ofstream config(std::string(argv[3]) + "/config.tsv");
    config << "# densus_snapshot of " << argv[1] << "\nx\ty\tradius\tkind\n";
    for (std::size_t i = 0; i < p.size(); ++i)
      config << p.x[i] << '\t' << p.y[i] - y0 << '\t' << p.radius[i] << '\t'
             << static_cast<int>(p.kind[i]) << '\n';
    const H5Reader result(argv[2]);
    const std::string name = result.exists("profiles/u_f") ? "u_f" : "u_p";
    const auto y = result.dataset_doubles("profiles/y");
    const auto u = result.dataset_doubles("profiles/" + name);
    if (y.size() != u.size() || y.empty())
      throw std::runtime_error(std::string(argv[2]) + ": profiles/y and profiles/" + name +
                               " differ in length or are empty");
    std::ofstream profile(std::string(argv[3]) + "/profile.tsv");
    profile << "# densus_snapshot: profiles/" << name << " of " << argv[2] << "\ny\tu_f\n";
    for (std::size_t k = 0; k < y.size(); ++k) profile << y[k] << '\t' << u[k] << '\n';
    if (!config || !profile) throw std::runtime_error(std::string("cannot write in ") + argv[3]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "densus_snapshot: %s\n", e.what());
    return 1;
  }
  return 0;
}
