#include "campaigns/runner/step_costs.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "engine/io/h5.hpp"

namespace densus::campaign {

StepCosts::Kind StepCosts::kind_of(const RunParams& p) {
  if (p.lubrication) return lubricated;
  return p.I_over_J > 0.0 ? wet : dry;
}

std::string StepCosts::describe() const {
  static const char* names[3] = {"dry", "wet", "with lubrication"};
  std::string out;
  for (int k = 0; k < 3; ++k) {
    char buf[96];
    if (runs[k] > 0)
      std::snprintf(buf, sizeof buf, "%.3g %s (median of %d runs here)", ns[k], names[k],
                    runs[k]);
    else
      std::snprintf(buf, sizeof buf, "%.3g %s (default)", ns[k], names[k]);
    out += (k ? ", " : "") + std::string(buf);
  }
  return out + " ns per particle-step";
}

StepCosts measured_step_costs(const std::vector<std::string>& dirs, int min_runs) {
  namespace fs = std::filesystem;
  std::vector<double> seen[3];
  for (const std::string& dir : dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
      // <id>.h5 only: not <id>.state.h5 nor <id>.ckpt.h5
      if (e.path().extension() != ".h5" || e.path().stem().has_extension()) continue;
      try {
        H5Reader h5(e.path().string());
        if (h5.attr_int64("/", "complete") != 1) continue;
        const double rate = h5.attr_double("/run", "particle_steps_per_second");
        if (!(rate > 0.0)) continue;
        RunParams p;
        p.I_over_J = std::stod(h5.attr_string("/parameters", "I_over_J"));
        p.lubrication = std::stoll(h5.attr_string("/parameters", "lubrication"));
        seen[StepCosts::kind_of(p)].push_back(1e9 / rate);
      } catch (const std::exception&) {
        continue;
      }
    }
  }
  StepCosts costs;
  for (int k = 0; k < 3; ++k) {
    std::vector<double>& v = seen[k];
    if (static_cast<int>(v.size()) < std::max(1, min_runs)) continue;
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    costs.ns[k] = v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
    costs.runs[k] = static_cast<int>(v.size());
  }
  return costs;
}

}  // namespace densus::campaign
