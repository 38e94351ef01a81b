// densus_run: runs one point. Usage: densus_run key=value ... (densus_run --help lists keys).
#include <cstdio>
#include <exception>
#include <string>

#include "engine/run.hpp"

int main(int argc, char** argv) {
  using namespace densus;
  RunParams p;
  try {
    for (int a = 1; a < argc; ++a) {
      const std::string arg = argv[a];
      if (arg == "--help" || arg == "-h") {
        std::printf("usage: densus_run key=value ...\nunits: rho = P = d = 1\n\n");
        for (const ParamInfo& info : param_table())
          std::printf("  %-20s [%s] %s (default %s)\n", info.key.c_str(), info.unit.c_str(),
                      info.doc.c_str(), get_param(RunParams{}, info.key).c_str());
        return 0;
      }
      const auto eq = arg.find('=');
      if (eq == std::string::npos) throw std::invalid_argument("expected key=value, got '" + arg + "'");
      set_param(p, arg.substr(0, eq), arg.substr(eq + 1));
    }
    const RunReport r = run_point(p, "", [](double done, double total) {
      std::fprintf(stderr, "\rstrain %.3f / %.3f", done, total);
    });
    std::fprintf(stderr, "\n");
    std::printf("wrote %s: %lld steps, %.1f s, %.2f ns per particle-step\n", p.output.c_str(),
                static_cast<long long>(r.steps), r.wall_seconds,
                1e9 / r.particle_steps_per_second);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "densus_run: %s\n", e.what());
    return 1;
  }
  return 0;
}
