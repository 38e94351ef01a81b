#include "engine/observers/time_series.hpp"

#include <algorithm>

#include "engine/contact_forces.hpp"
#include "engine/scene.hpp"

namespace densus {

namespace {
double bulk_area(const Scene& s) {
  const Particles& p = s.particles;
  double a = 0.0;
  for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) a += p.radius[i] * p.radius[i];
  return 3.14159265358979323846 * a;
}
}  // namespace

const std::map<std::string, std::string>& TimeSeries::docs() {
  static const std::map<std::string, std::string> d = {
      {"strain", "imposed strain at the end of the interval [1]"},
      {"time", "time at the end of the interval [d sqrt(rho/P)]"},
      {"gap", "H = top.y - bottom.y, interval mean [d]"},
      {"normal_stress_top", "F_y of the grains on the top wall / L_x, interval mean [P]"},
      {"normal_stress_bottom", "-F_y of the grains on the bottom wall / L_x [P]"},
      {"shear_stress_top", "-F_x of the grains on the top wall / L_x [P]"},
      {"shear_stress_bottom", "F_x of the grains on the bottom wall / L_x [P]"},
      {"kinetic_energy", "bulk translation + rotation, at the end of the interval [P d^2]"},
      {"contacts_per_grain", "2 x bulk-bulk contacts / bulk grains, interval mean [1]"},
      {"sliding_fraction", "sliding / all contacts, interval mean [1]"},
      {"max_overlap", "largest overlap / smaller diameter in the interval [1]"},
      {"mu_wall", "shear_stress_top / normal_stress_top of the interval (whole cell) [1]"},
      {"phi_cell", "bulk grain area / (L_x H), interval mean (whole cell, walls included) [1]"},
  };
  return d;
}

void TimeSeries::accumulate(const Scene& s, const ContactForces& c) {
  const double lx = s.box.lx;
  const Walls& w = s.walls;
  sums_["gap"] += w.gap();
  sums_["normal_stress_top"] += w.top.fy / lx;
  sums_["normal_stress_bottom"] += -w.bottom.fy / lx;
  sums_["shear_stress_top"] += -w.top.fx / lx;
  sums_["shear_stress_bottom"] += w.bottom.fx / lx;
  if (bulk_area_ == 0.0) bulk_area_ = bulk_area(s);  // constant: computed once
  sums_["phi_cell"] += bulk_area_ / (lx * w.gap());
  sums_["contacts_per_grain"] += 2.0 * c.bulk_contacts / bulk_count(s);
  sums_["sliding_fraction"] += c.contacts ? double(c.sliding) / c.contacts : 0.0;
  double& worst = sums_["max_overlap"];
  worst = std::max(worst, c.max_relative_overlap);
  ++steps_;
}

void TimeSeries::sample(const Scene& s) {
  if (steps_ == 0) return;
  for (auto& [name, sum] : sums_)
    columns_[name].push_back(name == "max_overlap" ? sum : sum / steps_);
  const auto& c = columns_;
  columns_["mu_wall"].push_back(c.at("shear_stress_top").back() / c.at("normal_stress_top").back());
  columns_["strain"].push_back(s.strain);
  columns_["time"].push_back(s.time);
  columns_["kinetic_energy"].push_back(kinetic_energy(s));
  sums_.clear();
  steps_ = 0;
}

}  // namespace densus
