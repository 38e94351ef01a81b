#include "engine/run.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

#include "engine/contact_forces.hpp"
#include "engine/guard.hpp"
#include "engine/io/checkpoint.hpp"
#include "engine/io/h5.hpp"
#include "engine/observers/steady_state.hpp"
#include "engine/preparation.hpp"

namespace densus {

namespace {
constexpr std::int64_t schema_version = 1;
using Clock = std::chrono::steady_clock;

std::string stem(const std::string& output) {
  const std::string ext = ".h5";
  return output.size() > ext.size() && output.ends_with(ext)
             ? output.substr(0, output.size() - ext.size())
             : output;
}

std::map<std::string, std::string> parameter_text(const RunParams& p) {
  std::map<std::string, std::string> m;
  for (const ParamInfo& info : param_table()) m[info.key] = get_param(p, info.key);
  return m;
}

/// Parameters that change the trajectory; a checkpoint is reused only if these match.
bool same_trajectory(const std::map<std::string, std::string>& a,
                     const std::map<std::string, std::string>& b) {
  for (const auto& [key, value] : a) {
    if (is_provenance_key(key)) continue;
    auto it = b.find(key);
    if (it == b.end() || it->second != value) return false;
  }
  return true;
}

void make_parent_dir(const std::string& path) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
}

void write_summary(H5Writer& h5, const Summary& summary, const std::string& status) {
  h5.attr("summary", "status", status);
  h5.attr("summary", "first_sample", static_cast<std::int64_t>(summary.first_sample));
  h5.attr("summary", "steady", static_cast<std::int64_t>(summary.steady));
  for (const auto& [name, b] : summary.values) {
    const std::string g = "summary/" + name;
    h5.attr(g, "mean", b.mean);
    h5.attr(g, "stderr", b.std_error);
    h5.attr(g, "n_blocks", static_cast<std::int64_t>(b.n_blocks));
    h5.attr(g, "converged", static_cast<std::int64_t>(b.converged));
    h5.attr(g, "tau_int", b.tau_int);
  }
}

void write_result(const RunParams& p, const std::string& campaign_text, const Scene& s,
                  const LudingParams& c, const RunReport& r, const Summary& summary) {
  make_parent_dir(p.output);
  H5Writer h5(p.output);
  h5.attr("/", "schema_version", schema_version);
  h5.attr("/", "git_version", std::string(DENSUS_GIT_VERSION));
  h5.attr("/", "build_flags", std::string(DENSUS_BUILD_FLAGS));
  h5.attr("/", "campaign_text", campaign_text);
  h5.attr("/", "complete", std::int64_t{r.status == "converged" || r.status == "strain_cap"});
  h5.attr("/", "started_from", r.started_from);
  for (const auto& [key, value] : parameter_text(p)) h5.attr("/parameters", key, value);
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
  write_summary(h5, summary, r.status);
  h5.commit();
}

struct Engine {
  Scene scene;
  StepPipeline pipeline;
  LudingParams contact;
};

Engine build_engine(const RunParams& p, RunReport& report, std::map<std::string, double>& loop) {
  Engine e;
  e.contact = luding_from_restitution(p.kn, p.restitution, p.mu_p);
  e.pipeline.add(std::make_unique<ContactForces>(e.contact));
  const double shear_rate = control_numbers(p).shear_rate;
  const auto params = parameter_text(p);
  const std::string ckpt = checkpoint_path(p);
  if (std::filesystem::exists(ckpt)) {
    Checkpoint c = read_checkpoint(ckpt);
    if (same_trajectory(params, c.parameters)) {
      e.scene = std::move(c.scene);
      report.series.restore(std::move(c.series));
      loop = std::move(c.protocol);
      report.started_from = "checkpoint";
      return e;
    }
    std::filesystem::remove(ckpt);  // stale: another parameter set wrote it
  }
  CellParams cell;
  cell.n_grains = static_cast<std::size_t>(p.n_grains);
  cell.aspect = p.aspect;
  cell.wall_mass_factor = p.wall_mass_factor;
  cell.skin = p.skin;
  cell.seed = static_cast<std::uint64_t>(p.seed);
  if (!p.start_from.empty()) {
    Checkpoint c = read_checkpoint(p.start_from);
    if (c.scene.particles.bulk_end - c.scene.particles.bulk_begin != cell.n_grains)
      throw std::invalid_argument("start_from '" + p.start_from + "' has " +
                                  std::to_string(c.scene.particles.bulk_end -
                                                 c.scene.particles.bulk_begin) +
                                  " grains, this point wants " + std::to_string(cell.n_grains));
    e.scene = std::move(c.scene);
    report.started_from = p.start_from;
  } else {
    e.scene = make_shear_cell(cell);
    report.started_from = "fresh";
  }
  e.scene.dt = contact_limited_dt(e.contact, cell.d_min, p.dt_fraction);
  if (p.start_from.empty()) compress_to_jammed(e.scene, e.pipeline, CompressParams{});
  // A continued point resets its grains to the new affine profile: otherwise the mean flow
  // takes > 100 strains to follow the new wall speed (PHYSICS-NOTES, pitfalls).
  start_shear(e.scene, e.pipeline, shear_rate);
  loop["strain0"] = e.scene.strain;
  loop["step0"] = static_cast<double>(e.scene.step);
  loop["next_sample"] = e.scene.strain + p.sample_strain;
  loop["next_check"] = e.scene.strain + p.check_strain;
  loop["wall_seconds"] = 0.0;
  return e;
}
}  // namespace

std::string checkpoint_path(const RunParams& p) { return stem(p.output) + ".ckpt.h5"; }
std::string state_path(const RunParams& p) { return stem(p.output) + ".state.h5"; }

RunReport run_point(const RunParams& p, const std::string& campaign_text,
                    const RunHooks& hooks) {
  validate(p);
  const auto start = Clock::now();
  RunReport report;
  std::map<std::string, double> loop;
  Engine e = build_engine(p, report, loop);
  Scene& s = e.scene;
  const ContactForces& contacts = *e.pipeline.find<ContactForces>();
  const std::vector<std::string> stop_names = {"mu_wall", "phi_cell"};
  const std::map<std::string, double> targets = {{"mu_wall", p.target_mu_err},
                                                 {"phi_cell", p.target_phi_err}};
  const auto params = parameter_text(p);
  make_parent_dir(p.output);

  const double wall_before = loop["wall_seconds"];
  const std::int64_t step_start = s.step;
  auto last_checkpoint = Clock::now();
  const auto shear_start = Clock::now();
  report.status = "strain_cap";
  try {
    while (s.strain - loop["strain0"] < p.strain) {
      advance(s, e.pipeline);
      report.series.accumulate(s, contacts);
      if (s.strain < loop["next_sample"]) continue;
      check_state(p.output, s, contacts);
      report.series.sample(s);
      loop["next_sample"] += p.sample_strain;
      if (hooks.progress) hooks.progress(s.strain - loop["strain0"], p.strain);
      if (s.strain >= loop["next_check"]) {
        loop["next_check"] += p.check_strain;
        if (targets_reached(summarise(report.series.columns(), stop_names), targets)) {
          report.status = "converged";
          break;
        }
      }
      const bool stop = hooks.should_stop && hooks.should_stop();
      if (stop || std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >
                      p.checkpoint_seconds) {
        loop["wall_seconds"] =
            wall_before + std::chrono::duration<double>(Clock::now() - start).count();
        write_checkpoint(checkpoint_path(p), s, report.series.columns(), loop, params);
        last_checkpoint = Clock::now();
        if (stop) {
          report.status = "interrupted";
          return report;
        }
      }
    }
  } catch (const UnstableRun& err) {
    // Keep what was measured, marked incomplete (complete = 0), then let the caller know.
    report.status = std::string("unstable: ") + err.what();
    report.steps = s.step - static_cast<std::int64_t>(loop["step0"]);
    write_result(p, campaign_text, s, e.contact, report,
                 summarise(report.series.columns(), stop_names));
    throw;
  }
  const auto end = Clock::now();
  report.steps = s.step - static_cast<std::int64_t>(loop["step0"]);
  report.dt = s.dt;
  report.lx = s.box.lx;
  report.wall_seconds = wall_before + std::chrono::duration<double>(end - start).count();
  report.particle_steps_per_second =
      static_cast<double>(s.step - step_start) * s.particles.size() /
      std::chrono::duration<double>(end - shear_start).count();
  const Summary summary = summarise(report.series.columns(), stop_names);
  write_checkpoint(state_path(p), s, {}, {}, params);
  write_result(p, campaign_text, s, e.contact, report, summary);
  std::filesystem::remove(checkpoint_path(p));
  return report;
}

}  // namespace densus
