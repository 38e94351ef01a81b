#include "analysis/flow_points.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "analysis/table.hpp"

namespace densus::analysis {

FlowPoints read_flow_points(const std::string& path) {
  const Table table = Table::read(path);
  FlowPoints p;
  p.I_over_J = table.numeric_column("I_over_J");
  p.I = table.numeric_column("I");
  p.J = table.numeric_column("J");
  p.phi = table.numeric_column("phi");
  p.phi_err = table.numeric_column("phi_err");
  p.mu = table.numeric_column("mu");
  p.mu_err = table.numeric_column("mu_err");
  // Sign checks here, where the file line is known.
  const auto require_positive = [&](const std::vector<double>& v, const char* name) {
    for (std::size_t r = 0; r < v.size(); ++r)
      if (!(v[r] > 0.0))
        throw TableError(path + ":" + std::to_string(table.line_of_row(r)) + ": column '" + name +
                         "': " + format_number(v[r]) + " must be positive");
  };
  require_positive(p.I_over_J, "I_over_J");
  require_positive(p.I, "I");
  require_positive(p.J, "J");
  require_positive(p.phi_err, "phi_err");
  require_positive(p.mu_err, "mu_err");
  if (p.size() == 0) throw TableError(path + ": the points table has no data rows");
  if (table.has_column("pressure") && table.has_column("wall_pressure")) {
    const std::vector<double> band = table.numeric_column("pressure");
    const std::vector<double> wall = table.numeric_column("wall_pressure");
    for (std::size_t r = 0; r < band.size(); ++r)
      if (!(std::abs(band[r] / wall[r] - 1.0) <= kPressureImbalance))
        p.warnings.push_back(path + ":" + std::to_string(table.line_of_row(r)) +
                             ": the band's P^p = " + format_number(band[r]) +
                             " differs from the wall's load " + format_number(wall[r]) +
                             " by more than 10 %: not yet steady (kept in the fits)");
  }
  return p;
}

void check_flow_points(const FlowPoints& p, const std::string& source) {
  const std::size_t n = p.size();
  const std::vector<std::pair<const std::vector<double>*, const char*>> columns = {
      {&p.I_over_J, "I_over_J"}, {&p.I, "I"},   {&p.J, "J"},          {&p.phi, "phi"},
      {&p.phi_err, "phi_err"},   {&p.mu, "mu"}, {&p.mu_err, "mu_err"}};
  for (const auto& [v, name] : columns) {
    if (v->size() != n)
      throw std::invalid_argument(source + ": column " + name + " has " +
                                  std::to_string(v->size()) + " values, I has " +
                                  std::to_string(n));
    for (std::size_t r = 0; r < n; ++r)
      if (!std::isfinite((*v)[r]))
        throw std::invalid_argument(source + ": point " + std::to_string(r) + ": " + name +
                                    " is not finite");
  }
  for (const auto& [v, name] : columns) {
    if (v == &p.phi || v == &p.mu) continue;
    for (std::size_t r = 0; r < n; ++r)
      if (!((*v)[r] > 0.0))
        throw std::invalid_argument(source + ": point " + std::to_string(r) + ": " + name + " = " +
                                    format_number((*v)[r]) + " must be positive");
  }
}

std::vector<Family> group_families(const std::vector<double>& I_over_J, double relative_tolerance) {
  std::vector<std::size_t> order(I_over_J.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return I_over_J[a] < I_over_J[b]; });
  std::vector<Family> families;
  double first = 0.0;  // smallest I/J of the current family: a chain of near values cannot drift
  for (const std::size_t r : order) {
    const double v = I_over_J[r];
    if (families.empty() || std::abs(v - first) > relative_tolerance * std::abs(first)) {
      families.push_back({});
      first = v;
    }
    families.back().rows.push_back(r);
  }
  for (auto& f : families) {
    f.I_over_J = I_over_J[f.rows.front()];  // the family's smallest I/J, as written
    std::sort(f.rows.begin(), f.rows.end());
  }
  return families;
}

}  // namespace densus::analysis
