#include "analysis/flow_points.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "analysis/rheology.hpp"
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
  p.source = path;
  for (std::size_t r = 0; r < p.size(); ++r) p.line.push_back(table.line_of_row(r));
  if (table.has_column("pressure") && table.has_column("wall_pressure")) {
    p.pressure = table.numeric_column("pressure");
    p.wall_pressure = table.numeric_column("wall_pressure");
  }
  if (table.has_column("inertial_number")) {
    p.imposed_I = table.numeric_column("inertial_number");
    require_positive(p.imposed_I, "inertial_number");
  }
  if (table.has_column("n_grains")) p.n_grains = table.numeric_column("n_grains");
  if (table.has_column("replicate_of"))
    for (std::size_t r = 0; r < p.size(); ++r)
      p.replicate_of.push_back(table.cell(r, "replicate_of"));
  return p;
}

namespace {
/// "12" (the file line), "8,11,35" (merged replicates) or "row 3": where a row came from.
std::string row_label(const FlowPoints& p, std::size_t r) {
  return r < p.merged_lines.size() ? p.merged_lines[r]
         : r < p.line.size()       ? std::to_string(p.line[r])
                                   : "row " + std::to_string(r);
}
}  // namespace

void drop_rows(FlowPoints& p, const std::vector<bool>& drop) {
  auto filter = [&](auto& v) {
    if (v.size() != drop.size()) return;
    std::size_t k = 0;
    for (std::size_t r = 0; r < drop.size(); ++r)
      if (!drop[r]) v[k++] = v[r];
    v.resize(k);
  };
  for (auto* v : {&p.I_over_J, &p.I, &p.J, &p.phi, &p.phi_err, &p.mu, &p.mu_err, &p.pressure,
                  &p.wall_pressure, &p.imposed_I, &p.n_grains})
    filter(*v);
  filter(p.line);
  filter(p.merged_lines);
  filter(p.replicate_of);
}

bool pressure_balanced(double pressure, double wall_pressure, double max_imbalance) {
  return std::abs(pressure / wall_pressure - 1.0) <= max_imbalance;
}

bool same_control_number(double a, double b) { return std::abs(a - b) <= 1e-9 * std::abs(a); }

std::vector<std::string> unbalanced_points(FlowPoints& p, double max_imbalance, bool keep) {
  std::vector<std::string> messages;
  if (p.pressure.size() != p.size() || p.wall_pressure.size() != p.size()) return messages;
  std::vector<bool> drop(p.size(), false);
  for (std::size_t r = 0; r < p.size(); ++r) {
    if (pressure_balanced(p.pressure[r], p.wall_pressure[r], max_imbalance)) continue;
    const double imbalance = p.pressure[r] / p.wall_pressure[r] - 1.0;
    drop[r] = !keep;
    messages.push_back(p.source + ":" + row_label(p, r) + ": the band's P^p = " +
                       format_number(p.pressure[r]) + " differs from the wall's load " +
                       format_number(p.wall_pressure[r]) + " by " +
                       format_number(std::round(1000.0 * imbalance) / 10.0) +
                       " %: not a steady flow; " + (keep ? "kept" : "left out of the fits"));
  }
  drop_rows(p, drop);
  return messages;
}

std::vector<bool> beyond_K(const FlowPoints& p, double alpha, double max_K) {
  std::vector<bool> beyond(p.size());
  for (std::size_t r = 0; r < p.size(); ++r)
    beyond[r] = !(K_number(alpha, p.I[r], p.J[r]) <= max_K);
  return beyond;
}

std::vector<std::string> points_beyond_K(FlowPoints& p, double alpha, double max_K) {
  const std::vector<bool> drop = beyond_K(p, alpha, max_K);
  std::vector<std::string> messages;
  for (std::size_t r = 0; r < p.size(); ++r)
    if (drop[r])
      messages.push_back(p.source + ":" + row_label(p, r) + ": K = J + alpha I^2 = " +
                         format_number(std::round(1e4 * K_number(alpha, p.I[r], p.J[r])) / 1e4) +
                         " is beyond the fitted range K <= " +
                         format_number(max_K) + "; left out of the fits");
  drop_rows(p, drop);
  return messages;
}

namespace {

/// Mean of values[rows].
double mean_of(const std::vector<double>& values, const std::vector<std::size_t>& rows) {
  double sum = 0.0;
  for (std::size_t r : rows) sum += values[r];
  return sum / static_cast<double>(rows.size());
}

struct MeanAndError {
  double mean, error, block, scatter;
};

/// Mean of values[rows], error max(block, scatter) (see merge_replicates).
MeanAndError replicate_mean(const std::vector<double>& values, const std::vector<double>& errors,
                            const std::vector<std::size_t>& rows) {
  const double n = static_cast<double>(rows.size());
  double sum_err2 = 0.0;
  for (std::size_t r : rows) sum_err2 += errors[r] * errors[r];
  const double mean = mean_of(values, rows);
  double ss = 0.0;
  for (std::size_t r : rows) ss += (values[r] - mean) * (values[r] - mean);
  const double block = std::sqrt(sum_err2) / n;
  const double scatter = std::sqrt(ss / (n - 1.0) / n);
  return {mean, std::max(block, scatter), block, scatter};
}

}  // namespace

std::vector<std::string> merge_replicates(FlowPoints& p) {
  std::vector<std::string> messages;
  const bool keyed = p.replicate_of.size() == p.size();
  const bool imposed = p.imposed_I.size() == p.size();
  if (!keyed && !imposed) return messages;
  const bool sized = p.n_grains.size() == p.size();
  std::vector<std::vector<std::size_t>> groups;  // in order of first appearance
  for (std::size_t r = 0; r < p.size(); ++r) {
    auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& rows) {
      const std::size_t q = rows[0];
      if (keyed) return p.replicate_of[q] == p.replicate_of[r];
      return same_control_number(p.I_over_J[q], p.I_over_J[r]) &&
             same_control_number(p.imposed_I[q], p.imposed_I[r]) &&
             (!sized || same_control_number(p.n_grains[q], p.n_grains[r]));
    });
    if (g == groups.end())
      groups.push_back({r});
    else
      g->push_back(r);
  }
  if (groups.size() == p.size()) return messages;

  FlowPoints merged;
  merged.source = p.source;
  const bool balance = p.pressure.size() == p.size() && p.wall_pressure.size() == p.size();
  for (const auto& rows : groups) {
    const MeanAndError phi = replicate_mean(p.phi, p.phi_err, rows);
    const MeanAndError mu = replicate_mean(p.mu, p.mu_err, rows);
    merged.I_over_J.push_back(p.I_over_J[rows[0]]);
    if (imposed) merged.imposed_I.push_back(p.imposed_I[rows[0]]);
    if (sized) merged.n_grains.push_back(p.n_grains[rows[0]]);
    if (keyed) merged.replicate_of.push_back(p.replicate_of[rows[0]]);
    merged.I.push_back(mean_of(p.I, rows));
    merged.J.push_back(mean_of(p.J, rows));
    merged.phi.push_back(phi.mean);
    merged.phi_err.push_back(phi.error);
    merged.mu.push_back(mu.mean);
    merged.mu_err.push_back(mu.error);
    if (balance) {
      merged.pressure.push_back(mean_of(p.pressure, rows));
      merged.wall_pressure.push_back(mean_of(p.wall_pressure, rows));
    }
    if (p.line.size() == p.size()) merged.line.push_back(p.line[rows[0]]);
    std::string lines;
    for (std::size_t r : rows)
      lines += (lines.empty() ? "" : ",") + row_label(p, r);  // before merging: file lines
    merged.merged_lines.push_back(lines);
    if (rows.size() < 2) continue;
    auto err = [](const char* name, const MeanAndError& m) {
      return std::string(name) + " " + format_number(m.mean) + " +- " + format_number(m.error) +
             " (seed scatter " + format_number(m.scatter) + ", block " + format_number(m.block) +
             ")";
    };
    messages.push_back(p.source + ":" + lines + ": " + std::to_string(rows.size()) +
                       " replicates of I/J = " + format_number(p.I_over_J[rows[0]]) +
                       (imposed ? ", imposed I = " + format_number(p.imposed_I[rows[0]]) : "") +
                       " merged into one point: " + err("phi", phi) + ", " + err("mu", mu));
  }
  p = std::move(merged);
  return messages;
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
