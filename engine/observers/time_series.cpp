#include "engine/observers/time_series.hpp"

#include <algorithm>

#include "engine/contact_forces.hpp"
#include "engine/integrator.hpp"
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
      {"cell_contacts_per_grain", "2 x bulk-bulk contacts / bulk grains, whole cell [1]"},
      {"cell_sliding_fraction", "sliding / all contacts, whole cell, interval mean [1]"},
      {"power_injected", "power fed by the walls and the load (integrator.hpp ledger) [P d "
                         "sqrt(P/rho)]"},
      {"power_drag", "Gamma_d+A, drag + Archimedes, whole cell [P d sqrt(P/rho)]"},
      {"power_fluid", "Gamma_fluid of the fluid profile, whole cell [P d sqrt(P/rho)]"},
      {"power_lubrication", "Gamma_lubr, lubrication films, whole cell [P d sqrt(P/rho)]"},
      {"max_overlap", "largest overlap / smaller diameter in the interval [1]"},
      {"phi_cell", "bulk grain area / (L_x H), interval mean (whole cell, walls included) [1]"},
  };
  return d;
}

std::string TimeSeries::doc(const std::string& name) {
  auto it = docs().find(name);
  if (it != docs().end()) return it->second;
  if (name.rfind("power_", 0) == 0)
    return "power dissipated by the term '" + name.substr(6) + "', whole cell [P d sqrt(P/rho)]";
  return "";
}

void TimeSeries::accumulate(const Scene& s, const ContactForces& c, const StepPipeline& pl) {
  if (term_keys_.size() != pl.terms.size()) {  // built once: no string work per step
    term_keys_.clear();
    for (const auto& t : pl.terms) term_keys_.push_back("power_" + std::string(t->name()));
  }
  for (std::size_t k = 0; k < pl.terms.size(); ++k) sums_[term_keys_[k]] += pl.power[k];
  sums_["power_injected"] += pl.injected_power;
  if (pl.fluid) {
    sums_["power_drag"] += pl.drag_power;
    sums_["power_fluid"] += pl.fluid_power;
  }
  if (pl.lubrication) sums_["power_lubrication"] += pl.lubrication_power;
  const double lx = s.box.lx;
  const Walls& w = s.walls;
  sums_["gap"] += w.gap();
  sums_["normal_stress_top"] += w.top.fy / lx;
  sums_["normal_stress_bottom"] += -w.bottom.fy / lx;
  sums_["shear_stress_top"] += -w.top.fx / lx;
  sums_["shear_stress_bottom"] += w.bottom.fx / lx;
  if (bulk_area_ == 0.0) bulk_area_ = bulk_area(s);  // constant: computed once
  sums_["phi_cell"] += bulk_area_ / (lx * w.gap());
  sums_["cell_contacts_per_grain"] += 2.0 * c.bulk_contacts / bulk_count(s);
  sums_["cell_sliding_fraction"] += c.contacts ? double(c.sliding) / c.contacts : 0.0;
  double& worst = sums_["max_overlap"];
  worst = std::max(worst, c.max_relative_overlap);
  ++steps_;
}

void TimeSeries::sample(const Scene& s) {
  if (steps_ == 0) return;
  for (auto& [name, sum] : sums_)
    columns_[name].push_back(name == "max_overlap" ? sum : sum / steps_);
  // No per-interval wall friction: before the walls touch it is 0/0, and the friction of the
  // walls is the ratio of the means of shear_stress_top and normal_stress_top anyway.
  columns_["strain"].push_back(s.strain);
  columns_["time"].push_back(s.time);
  columns_["kinetic_energy"].push_back(kinetic_energy(s));
  sums_.clear();
  steps_ = 0;
}

}  // namespace densus
