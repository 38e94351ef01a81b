#include "campaigns/runner/step_costs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "engine/io/h5.hpp"

namespace densus::campaign {

StepCosts::Kind StepCosts::kind_of(const RunParams& p) {
  if (p.lubrication) return lubricated;
  return p.I_over_J > 0.0 ? wet : dry;
}

double StepCosts::cap_share(const RunParams& p) const {
  if (!(p.target_mu_err > 0.0 || p.target_phi_err > 0.0) || !(p.inertial_number > 0.0))
    return 1.0;
  const double at = std::log10(p.inertial_number);
  const bool viscous = p.I_over_J <= 1.0;
  std::vector<double> near, side;
  for (const Stopped& r : stopped)
    if (std::abs(r.log_I - at) <= 0.3) {
      near.push_back(r.share);
      if (r.viscous == viscous) side.push_back(r.share);
    }
  const int enough = std::max(1, min_runs);
  if (static_cast<int>(side.size()) >= enough) near.swap(side);
  if (static_cast<int>(near.size()) < enough) return 1.0;
  std::sort(near.begin(), near.end());
  const std::size_t m = near.size() / 2;
  return near.size() % 2 ? near[m] : 0.5 * (near[m - 1] + near[m]);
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
  out += " ns per particle-step";
  if (!stopped.empty())
    out += "; runs with error targets at the share of their caps that the " +
           std::to_string(stopped.size()) + " such runs here took near their I";
  return out;
}

StepCosts measured_step_costs(const std::vector<std::string>& dirs, int min_runs) {
  namespace fs = std::filesystem;
  std::vector<double> seen[3];
  std::vector<StepCosts::Stopped> stopped;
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
        // The share of its cap, for a run that had error targets (older results may lack
        // the attributes: then their speed alone counts).
        try {
          auto number = [&](const char* key) {
            return std::stod(h5.attr_string("/parameters", key));
          };
          if (!(number("target_mu_err") > 0.0 || number("target_phi_err") > 0.0)) continue;
          const double per_strain = 1.0 / (h5.attr_double("/resolved", "shear_rate") *
                                            h5.attr_double("/resolved", "dt"));
          const double dilation = p.I_over_J > 0.0 ? number("dilation_strain") * per_strain : 0.0;
          const double taken = static_cast<double>(h5.attr_int64("/run", "steps")) + dilation;
          const double cap = number("strain") * per_strain + dilation;
          const double I = number("inertial_number");
          if (cap > 0.0 && taken > 0.0 && I > 0.0)
            stopped.push_back({std::log10(I), p.I_over_J <= 1.0, std::min(1.0, taken / cap)});
        } catch (const std::exception&) {
        }
      } catch (const std::exception&) {
        continue;
      }
    }
  }
  StepCosts costs;
  costs.stopped = std::move(stopped);
  costs.min_runs = min_runs;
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
