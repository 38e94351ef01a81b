#include "engine/observers/steady_state.hpp"

#include <algorithm>
#include <cmath>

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

BlockAverage derived_average(const std::vector<std::span<const double>>& series,
                             const std::function<double(const std::vector<double>&)>& f) {
  const std::size_t n = series.empty() ? 0 : series.front().size();
  std::vector<double> m(series.size(), 0.0);
  for (std::size_t a = 0; a < series.size(); ++a) {
    for (double x : series[a]) m[a] += x;
    m[a] /= static_cast<double>(std::max<std::size_t>(n, 1));
  }
  std::vector<double> grad(series.size());
  for (std::size_t a = 0; a < series.size(); ++a) {
    const double h = 1e-6 * (std::abs(m[a]) + 1e-12);
    std::vector<double> up = m, down = m;
    up[a] += h;
    down[a] -= h;
    grad[a] = (f(up) - f(down)) / (2.0 * h);
  }
  std::vector<double> z(n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t a = 0; a < series.size(); ++a) z[k] += grad[a] * series[a][k];
  BlockAverage out = block_average(z);
  out.mean = f(m);
  return out;
}

bool targets_reached(const Summary& s, const std::map<std::string, double>& targets,
                     double max_pressure_imbalance) {
  if (!s.steady) return false;
  auto band = s.values.find("pressure"), wall = s.values.find("cell.normal_stress_top");
  if (band != s.values.end() && wall != s.values.end() &&
      !(std::abs(band->second.mean / wall->second.mean - 1.0) <= max_pressure_imbalance))
    return false;
  for (const auto& [name, target] : targets) {
    if (!(target > 0.0)) return false;
    auto it = s.values.find(name);
    if (it == s.values.end() || !it->second.converged || it->second.std_error > target)
      return false;
  }
  return !targets.empty();
}

}  // namespace densus
