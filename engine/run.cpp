#include "engine/run.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

#include "engine/contact_forces.hpp"
#include "engine/io/h5.hpp"
#include "engine/observers/block_average.hpp"
#include "engine/preparation.hpp"

namespace densus {

namespace {
constexpr std::int64_t schema_version = 1;

/// Stops the run with a clear message when a value stops being finite or overlaps explode.
void guard(const Scene& s, const ContactForces& c) {
  const Particles& p = s.particles;
  for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i)
    if (!std::isfinite(p.x[i] + p.y[i] + p.vx[i] + p.vy[i] + p.omega[i])) {
      std::ostringstream m;
      m << "step " << s.step << ": grain " << i << " has a non-finite state (cause: forces "
        << "of the enabled terms; check dt_fraction and the stiff terms)";
      throw UnstableRun(m.str());
    }
  if (c.max_relative_overlap > 0.2) {
    std::ostringstream m;
    m << "step " << s.step << ": overlap of " << c.max_relative_overlap
      << " of a diameter (cause: contact term; dt too large or kn too small for P)";
    throw UnstableRun(m.str());
  }
  if (!std::isfinite(s.walls.top.y) || s.walls.gap() <= 0.0) {
    std::ostringstream m;
    m << "step " << s.step << ": the pressure control ran away (gap " << s.walls.gap() << ")";
    throw UnstableRun(m.str());
  }
}

void write_result(const RunParams& p, const std::string& campaign_text, const Scene& s,
                  const LudingParams& c, const RunReport& r) {
  const std::filesystem::path dir = std::filesystem::path(p.output).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
  H5Writer h5(p.output);
  h5.attr("/", "schema_version", schema_version);
  h5.attr("/", "git_version", std::string(DENSUS_GIT_VERSION));
  h5.attr("/", "build_flags", std::string(DENSUS_BUILD_FLAGS));
  h5.attr("/", "campaign_text", campaign_text);
  h5.attr("/", "complete", std::int64_t{1});
  for (const ParamInfo& info : param_table())
    h5.attr("/parameters", info.key, get_param(p, info.key));
  const ControlNumbers cn = control_numbers(p);
  h5.attr("/resolved", "viscosity", cn.viscosity);
  h5.attr("/resolved", "shear_rate", cn.shear_rate);
  h5.attr("/resolved", "dt", s.dt);
  h5.attr("/resolved", "lx", s.box.lx);
  h5.attr("/resolved", "kt", c.kt);
  h5.attr("/resolved", "beta_n", c.beta_n);
  h5.attr("/resolved", "beta_t", c.beta_t);
  h5.attr("/run", "wall_seconds", r.wall_seconds);
  h5.attr("/run", "steps", r.steps);
  h5.attr("/run", "particle_steps_per_second", r.particle_steps_per_second);
  for (const auto& [name, values] : r.series.columns()) {
    h5.dataset("timeseries/" + name, values);
    h5.attr("timeseries/" + name, "doc", TimeSeries::docs().at(name));
  }
  h5.commit();
}
}  // namespace

RunReport run_point(const RunParams& p, const std::string& campaign_text,
                    const std::function<void(double, double)>& progress) {
  validate(p);
  const auto start = std::chrono::steady_clock::now();
  CellParams cell;
  cell.n_grains = static_cast<std::size_t>(p.n_grains);
  cell.aspect = p.aspect;
  cell.wall_mass_factor = p.wall_mass_factor;
  cell.skin = p.skin;
  cell.seed = static_cast<std::uint64_t>(p.seed);
  LudingParams contact = luding_from_restitution(p.kn, p.restitution, p.mu_p);

  Scene s = make_shear_cell(cell);
  s.dt = contact_limited_dt(contact, cell.d_min, p.dt_fraction);
  StepPipeline pipeline;
  pipeline.add(std::make_unique<ContactForces>(contact));
  const ContactForces& contacts = *pipeline.find<ContactForces>();
  compress_to_jammed(s, pipeline, CompressParams{});

  const ControlNumbers cn = control_numbers(p);
  start_shear(s, pipeline, cn.shear_rate);
  RunReport report;
  const auto shear_start = std::chrono::steady_clock::now();
  const double strain0 = s.strain;
  const std::int64_t step0 = s.step;
  double next_sample = strain0 + p.sample_strain;
  while (s.strain - strain0 < p.strain) {
    advance(s, pipeline);
    report.series.accumulate(s, contacts);
    if (s.strain >= next_sample) {
      guard(s, contacts);
      report.series.sample(s);
      next_sample += p.sample_strain;
      if (progress) progress(s.strain - strain0, p.strain);
    }
  }
  report.steps = s.step - step0;
  report.dt = s.dt;
  report.lx = s.box.lx;
  const auto end = std::chrono::steady_clock::now();
  report.wall_seconds = std::chrono::duration<double>(end - start).count();
  report.particle_steps_per_second = static_cast<double>(report.steps) * s.particles.size() /
                                     std::chrono::duration<double>(end - shear_start).count();
  write_result(p, campaign_text, s, contact, report);
  return report;
}

}  // namespace densus
