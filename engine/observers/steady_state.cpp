#include "engine/observers/steady_state.hpp"

#include <algorithm>

namespace densus {

Summary summarise(const std::map<std::string, std::vector<double>>& series,
                  const std::vector<std::string>& stop_names) {
  Summary out;
  out.steady = true;
  for (const std::string& name : stop_names) {
    auto it = series.find(name);
    if (it == series.end()) continue;
    const auto start = steady_state_start(it->second);
    if (!start) {
      out.steady = false;
      out.first_sample = std::max(out.first_sample, it->second.size() / 2);
    } else {
      out.first_sample = std::max(out.first_sample, *start);
    }
  }
  for (const auto& [name, v] : series) {
    if (v.size() <= out.first_sample) continue;
    out.values[name] = block_average(std::span<const double>(v).subspan(out.first_sample));
  }
  return out;
}

bool targets_reached(const Summary& s, const std::map<std::string, double>& targets) {
  if (!s.steady) return false;
  for (const auto& [name, target] : targets) {
    if (!(target > 0.0)) return false;
    auto it = s.values.find(name);
    if (it == s.values.end() || !it->second.converged || it->second.std_error > target)
      return false;
  }
  return !targets.empty();
}

}  // namespace densus
