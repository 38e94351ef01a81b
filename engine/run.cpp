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
#include "engine/lubrication.hpp"
#include "engine/observers/band_observer.hpp"
#include "engine/observers/steady_state.hpp"
#include "engine/preparation.hpp"
#include "engine/version.hpp"

namespace densus {

namespace {
constexpr std::int64_t schema_version = 1;
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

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
    // How stderr was obtained (BlockMethod): 0 Lee's plateau, 1 extrapolated blocking curve,
    // 2 coarsest level (too short to fit). A number, as every summary attribute.
    h5.attr(g, "error_method", static_cast<std::int64_t>(b.method));
  }
}

void write_result(const RunParams& p, const std::string& campaign_text, const Scene& s,
                  const LudingParams& c, const RunReport& r, const Summary& summary,
                  const BandObserver& band, const StepPipeline& pipeline) {
  make_parent_dir(p.output);
  H5Writer h5(p.output);
  h5.attr("/", "schema_version", schema_version);
  h5.attr("/", "git_version", std::string(git_version()));
  h5.attr("/", "build_flags", std::string(build_flags()));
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
  h5.attr("/resolved", "drag_size_factor",
          std::string(p.stokes_size_factor ? "stokes: 3 pi eta d_i" : "paper: 3 pi eta"));
  if (pipeline.fluid)
    h5.attr("/resolved", "profile_scheme",
            std::string(pipeline.fluid->profile().scheme() == ProfileScheme::semi_implicit
                            ? "semi_implicit"
                            : "explicit_paper"));
  for (const auto& [name, values] : r.series.columns()) {
    h5.dataset("timeseries/" + name, values);
    h5.attr("timeseries/" + name, "doc", TimeSeries::doc(name));
  }
  for (const auto& [name, values] : band.series) {
    h5.dataset("band/" + name, values);
    h5.attr("band/" + name, "doc", BandObserver::doc(name));
  }
  auto profiles = band.profiles(summary.first_sample);
  if (pipeline.fluid && profiles.count("y")) {
    std::vector<double> uf;
    for (double y : profiles["y"])
      uf.push_back(pipeline.fluid->profile().velocity(s.walls.bottom.y + y));
    profiles["u_f"] = std::move(uf);
  }
  for (const auto& [name, values] : profiles) h5.dataset("profiles/" + name, values);
  write_summary(h5, summary, r.status);
  h5.commit();
}

/// The lubrication forces of the last step as pair forces (impulse / dt), for the stress.
void film_forces(const Lubrication& lub, const Scene& s, PairForces& out) {
  out.clear();
  const NeighbourList& nl = lub.pairs();
  const Particles& p = s.particles;
  for (std::size_t k = 0; k < nl.size(); ++k) {
    const double jn = lub.impulse_n()[k], jt = lub.impulse_t()[k];
    if (jn == 0.0 && jt == 0.0) continue;
    const std::uint32_t i = nl.first[k], j = nl.second[k];
    const double dx = s.box.wrap_dx(p.x[i] - p.x[j]), dy = p.y[i] - p.y[j];
    const double d = std::sqrt(dx * dx + dy * dy), nx = dx / d, ny = dy / d;
    out.i.push_back(i);
    out.j.push_back(j);
    out.fx.push_back((jn * nx - jt * ny) / s.dt);
    out.fy.push_back((jn * ny + jt * nx) / s.dt);
  }
}

/// What the fluid terms carry from step to step (into `out`).
void pack_terms(const StepPipeline& pipeline, std::map<std::string, std::vector<double>>& out) {
  if (pipeline.fluid)
    for (auto& [name, v] : pipeline.fluid->state()) out["fluid." + name] = std::move(v);
  if (pipeline.lubrication)
    for (auto& [name, v] : pipeline.lubrication->state()) out["films." + name] = std::move(v);
}

/// Everything the observers and the fluid terms hold, as named series for a checkpoint
/// (dots, not slashes).
std::map<std::string, std::vector<double>> pack(const TimeSeries& ts, const BandObserver& band,
                                                const StepPipeline& pipeline) {
  std::map<std::string, std::vector<double>> out = ts.columns();
  for (const auto& [name, v] : band.series) out["band." + name] = v;
  out["bins.n"] = {static_cast<double>(band.n_bins)};
  pack_terms(pipeline, out);
  for (std::size_t k = 0; k < band.profile_blocks.size(); ++k) {
    const ProfileBlock& b = band.profile_blocks[k];
    const std::string key = "profile." + std::to_string(k) + ".";
    out[key + "meta"] = {static_cast<double>(b.first_sample), static_cast<double>(b.samples),
                         b.gap};
    out[key + "phi"] = b.phi;
    out[key + "mass"] = b.mass;
    out[key + "momentum"] = b.momentum;
    out[key + "sigma_xx"] = b.sigma_xx;
    out[key + "sigma_xy"] = b.sigma_xy;
    out[key + "sigma_yy"] = b.sigma_yy;
  }
  return out;
}

/// Restores pack_terms()'s entries of `in` into the fluid terms, and removes them from `in`.
void unpack_terms(std::map<std::string, std::vector<double>>& in, StepPipeline& pipeline,
                  const Scene& s) {
  std::map<std::string, std::vector<double>> fluid, films;
  for (auto it = in.begin(); it != in.end();) {
    const std::string& name = it->first;
    if (name.rfind("fluid.", 0) == 0)
      fluid[name.substr(6)] = std::move(it->second);
    else if (name.rfind("films.", 0) == 0)
      films[name.substr(6)] = std::move(it->second);
    else {
      ++it;
      continue;
    }
    it = in.erase(it);
  }
  // A fresh run has none of these; a checkpoint of a wet run has them all.
  if (pipeline.fluid && !fluid.empty()) pipeline.fluid->restore(fluid, s);
  if (pipeline.lubrication && !films.empty()) pipeline.lubrication->restore(films);
}

void unpack(std::map<std::string, std::vector<double>> in, TimeSeries& ts, BandObserver& band,
            StepPipeline& pipeline, const Scene& s) {
  unpack_terms(in, pipeline, s);
  std::map<std::string, std::vector<double>> columns;
  for (auto& [name, v] : in) {
    if (name == "bins.n") {
      band.n_bins = static_cast<int>(v.at(0));
    } else if (name.rfind("band.", 0) == 0) {
      band.series[name.substr(5)] = std::move(v);
    } else if (name.rfind("profile.", 0) == 0) {
      const std::size_t dot = name.find('.', 8);
      const std::size_t k = std::stoul(name.substr(8, dot - 8));
      if (band.profile_blocks.size() <= k) band.profile_blocks.resize(k + 1);
      ProfileBlock& b = band.profile_blocks[k];
      const std::string field = name.substr(dot + 1);
      if (field == "meta") {
        b.first_sample = static_cast<std::size_t>(v.at(0));
        b.samples = static_cast<std::size_t>(v.at(1));
        b.gap = v.at(2);
      } else if (field == "phi") b.phi = std::move(v);
      else if (field == "mass") b.mass = std::move(v);
      else if (field == "momentum") b.momentum = std::move(v);
      else if (field == "sigma_xx") b.sigma_xx = std::move(v);
      else if (field == "sigma_xy") b.sigma_xy = std::move(v);
      else if (field == "sigma_yy") b.sigma_yy = std::move(v);
    } else {
      columns[name] = std::move(v);
    }
  }
  ts.restore(std::move(columns));
}

/// The point's summary: the transient is cut on the band's phi and mu; ratios (mu, I, J, K,
/// St, dissipation fractions) are ratios of means with linearised errors (steady_state.hpp).
Summary point_summary(const BandObserver& band, const TimeSeries& ts, double viscosity,
                      double alpha) {
  Summary out = summarise(band.series, {"phi", "mu"});
  const std::size_t first = out.first_sample;
  auto tail = [&](const std::vector<double>& v, std::size_t from) {
    return std::span<const double>(v).subspan(std::min(from, v.size()));
  };
  if (band.series.count("pressure") && band.series.at("pressure").size() > first) {
    const auto P = tail(band.series.at("pressure"), first);
    const auto tau = tail(band.series.at("shear_stress"), first);
    const auto rate = tail(band.series.at("shear_rate"), first);
    const double eta = viscosity;
    out.values["mu"] = derived_average({tau, P}, [](auto& m) { return m[0] / m[1]; });
    out.values["inertial_number"] =
        derived_average({rate, P}, [](auto& m) { return m[0] / std::sqrt(m[1]); });
    out.values["viscous_number"] =
        derived_average({rate, P}, [eta](auto& m) { return eta * m[0] / m[1]; });
    out.values["K"] = derived_average({rate, P}, [eta, alpha](auto& m) {
      return eta * m[0] / m[1] + alpha * m[0] * m[0] / m[1];
    });
    if (eta > 0.0)
      out.values["stokes_number"] = derived_average({rate}, [eta](auto& m) { return m[0] / eta; });
    if (band.series.count("fluid_shear_stress")) {  // the fluid's share of the shear stress
      const auto tau_f = tail(band.series.at("fluid_shear_stress"), first);
      out.values["fluid_stress_share"] =
          derived_average({tau_f, tau}, [](auto& m) { return m[0] / (m[0] + m[1]); });
    }
  }
  // The wall and ledger series, cut at the same strain.
  std::size_t from = 0;
  if (band.series.count("strain") && first < band.series.at("strain").size()) {
    const double cut = band.series.at("strain")[first];
    const auto& strain = ts.column("strain");
    while (from < strain.size() && strain[from] < cut) ++from;
  }
  for (const auto& [name, v] : ts.columns())
    if (v.size() > from) out.values["cell." + name] = block_average(tail(v, from));
  std::vector<std::string> dissipation;
  for (const auto& [name, v] : ts.columns())
    if (name.rfind("power_", 0) == 0 && name != "power_injected") dissipation.push_back(name);
  std::vector<std::span<const double>> parts;
  for (const auto& name : dissipation) parts.push_back(tail(ts.column(name), from));
  if (!parts.empty() && !parts.front().empty())
    for (std::size_t a = 0; a < dissipation.size(); ++a)
      out.values["fraction_" + dissipation[a].substr(6)] =
          derived_average(parts, [a](auto& m) {
            double total = 0.0;
            for (double x : m) total += x;
            return total > 0.0 ? m[a] / total : 0.0;
          });
  return out;
}

struct Engine {
  Scene scene;
  StepPipeline pipeline;
  LudingParams contact;
};

/// Drag + Archimedes + fluid profile when eta_f > 0, lubrication when asked for.
void add_fluid_terms(const RunParams& p, Engine& e) {
  const double eta = control_numbers(p).viscosity;
  if (eta <= 0.0) return;
  FluidParams fp;
  fp.viscosity = eta * p.fluid_viscosity_factor;  // J, the drag and the films keep eta
  fp.profile_every = static_cast<int>(p.profile_every);
  fp.profile_memory = static_cast<int>(p.profile_memory);
  fp.n_slabs = static_cast<int>(p.n_slabs);  // 0: FluidParams picks d/3 slabs
  DragParams dp;
  dp.viscosity = eta;
  dp.stokes_size_factor = p.stokes_size_factor != 0;
  dp.archimedes = p.archimedes != 0;
  dp.archimedes_phi = p.archimedes_phi;
  dp.archimedes_sphere_volume = p.archimedes_sphere_volume != 0;
  e.pipeline.fluid = make_fluid_coupling(fp, dp, e.scene);
  if (p.lubrication) {
    LubricationParams lp;
    lp.viscosity = eta;
    lp.delta = p.lubrication_delta;
    e.pipeline.lubrication = std::make_unique<Lubrication>(lp);
  }
}

/// The free-dilation preparation from `start` to `end` (relax_dilation), checkpointed like the
/// shear: every checkpoint_seconds, and when a stop is requested. `wall_before`: seconds this
/// point ran before `since` (a resumed one). False if stopped.
bool dilate(Engine& e, const RunParams& p, double start, double end, double wall_before,
            Clock::time_point since, const RunHooks& hooks) {
  auto last_checkpoint = Clock::now();
  auto poll = [&](double done) {
    if (hooks.dilation_progress) hooks.dilation_progress(done, end - start);
    const bool stop = hooks.should_stop && hooks.should_stop();
    if (stop || seconds_since(last_checkpoint) > p.checkpoint_seconds) {
      std::map<std::string, std::vector<double>> terms;
      pack_terms(e.pipeline, terms);
      const double wall = wall_before + seconds_since(since);
      write_checkpoint(checkpoint_path(p), e.scene, terms,
                       {{"dilation_start", start}, {"dilation_end", end}, {"wall_seconds", wall}},
                       parameter_text(p));
      last_checkpoint = Clock::now();
    }
    return !stop;
  };
  return relax_dilation(e.scene, e.pipeline, start, end, poll);
}

/// The protocol's counters at the start of the measured shear.
void start_measuring(const RunParams& p, const Scene& s, double wall_seconds,
                     std::map<std::string, double>& loop) {
  loop["strain0"] = s.strain;
  loop["step0"] = static_cast<double>(s.step);
  loop["next_sample"] = s.strain + p.sample_strain;
  loop["next_check"] = s.strain + p.check_strain;
  loop["wall_seconds"] = wall_seconds;
}

Engine build_engine(const RunParams& p, RunReport& report, std::map<std::string, double>& loop,
                    std::map<std::string, std::vector<double>>& series, const RunHooks& hooks,
                    Clock::time_point since) {
  Engine e;
  e.contact = luding_from_restitution(p.kn, p.restitution, p.mu_p);
  Threads threads;
  threads.count = static_cast<int>(p.threads);
  e.pipeline.set_threads(threads);
  e.pipeline.add(std::make_unique<ContactForces>(e.contact));
  const ControlNumbers cn = control_numbers(p);
  const double shear_rate = cn.shear_rate;
  const auto params = parameter_text(p);
  const std::string ckpt = checkpoint_path(p);
  if (std::filesystem::exists(ckpt)) {
    Checkpoint c = read_checkpoint(ckpt);
    if (same_trajectory(params, c.parameters)) {
      e.scene = std::move(c.scene);
      add_fluid_terms(p, e);
      report.started_from = "checkpoint";
      if (c.protocol.count("dilation_end")) {  // stopped in the free dilation: go on with it
        unpack_terms(c.series, e.pipeline, e.scene);
        const double wall = c.protocol["wall_seconds"];
        if (!dilate(e, p, c.protocol["dilation_start"], c.protocol["dilation_end"], wall, since,
                    hooks))
          report.status = "interrupted";
        start_measuring(p, e.scene, wall, loop);
        return e;
      }
      series = std::move(c.series);
      loop = std::move(c.protocol);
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
  add_fluid_terms(p, e);  // the packing is prepared dry; the fluid starts with the shear
  // A continued point resets its grains to the new affine profile: otherwise the mean flow
  // takes > 100 strains to follow the new wall speed (PHYSICS-NOTES, pitfalls).
  start_shear(e.scene, e.pipeline, shear_rate);
  // The gap first follows the shear's dilatancy freely (preparation.hpp), so that the samples
  // do not open on a Darcy transient of many strains. The compression before is not
  // checkpointed (seconds); a stop there keeps nothing and a rerun starts afresh.
  if (!dilate(e, p, e.scene.strain, e.scene.strain + p.dilation_strain, 0.0, since, hooks))
    report.status = "interrupted";
  start_measuring(p, e.scene, 0.0, loop);
  return e;
}
}  // namespace

std::string checkpoint_path(const RunParams& p) { return stem(p.output) + ".ckpt.h5"; }
std::string state_path(const RunParams& p) { return stem(p.output) + ".state.h5"; }
std::string progress_path(const RunParams& p) { return stem(p.output) + ".progress"; }

RunReport run_point(const RunParams& p, const std::string& campaign_text,
                    const RunHooks& hooks) {
  validate(p);
  const auto start = Clock::now();
  RunReport report;
  std::map<std::string, double> loop;
  std::map<std::string, std::vector<double>> saved;
  Engine e = build_engine(p, report, loop, saved, hooks, start);
  if (report.status == "interrupted") return report;
  Scene& s = e.scene;
  ContactForces& contacts = *e.pipeline.find<ContactForces>();
  const ControlNumbers cn = control_numbers(p);
  BandParams bp;
  bp.margin = p.band_margin;
  bp.alpha = p.alpha;
  bp.viscosity = cn.viscosity;
  BandObserver band(bp);
  unpack(std::move(saved), report.series, band, e.pipeline, s);
  // The band is sampled ten times per time-series sample, on the steps counted from the
  // start of shear (so a resumed run samples the same steps).
  const std::int64_t band_every = std::max<std::int64_t>(
      1, std::llround(0.1 * p.sample_strain / (cn.shear_rate * s.dt)));
  const std::map<std::string, double> targets = {{"mu", p.target_mu_err},
                                                 {"phi", p.target_phi_err}};
  const auto params = parameter_text(p);
  make_parent_dir(p.output);
  std::vector<NamedPairForces> extra;
  PairForces film_pairs;
  if (e.pipeline.lubrication) extra.push_back({"lubrication", &film_pairs});

  const double wall_before = loop["wall_seconds"];
  const std::int64_t step_start = s.step;
  const auto step0 = static_cast<std::int64_t>(loop["step0"]);
  auto last_checkpoint = Clock::now();
  const auto shear_start = Clock::now();
  report.status = "strain_cap";
  try {
    while (s.strain - loop["strain0"] < p.strain) {
      const bool band_step = (s.step + 1 - step0) % band_every == 0;
      contacts.set_record_pairs(band_step);
      advance(s, e.pipeline);
      report.series.accumulate(s, contacts, e.pipeline);
      if (band_step) {
        if (e.pipeline.lubrication) film_forces(*e.pipeline.lubrication, s, film_pairs);
        band.sample(s, contacts.pairs(), extra);
        if (e.pipeline.fluid) band.sample_fluid(s, e.pipeline.fluid->profile());
      }
      if (s.strain < loop["next_sample"]) continue;
      check_state(p.output, s, contacts);
      report.series.sample(s);
      loop["next_sample"] += p.sample_strain;
      if (hooks.progress) hooks.progress(s.strain - loop["strain0"], p.strain);
      if (s.strain >= loop["next_check"]) {
        loop["next_check"] += p.check_strain;
        if (targets_reached(point_summary(band, report.series, cn.viscosity, p.alpha), targets)) {
          report.status = "converged";
          break;
        }
      }
      const bool stop = hooks.should_stop && hooks.should_stop();
      if (stop || seconds_since(last_checkpoint) > p.checkpoint_seconds) {
        loop["wall_seconds"] = wall_before + seconds_since(start);
        write_checkpoint(checkpoint_path(p), s, pack(report.series, band, e.pipeline), loop,
                         params);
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
    report.steps = s.step - step0;
    write_result(p, campaign_text, s, e.contact, report,
                 point_summary(band, report.series, cn.viscosity, p.alpha), band, e.pipeline);
    throw;
  }
  const auto end = Clock::now();
  report.steps = s.step - step0;
  report.dt = s.dt;
  report.lx = s.box.lx;
  report.wall_seconds = wall_before + std::chrono::duration<double>(end - start).count();
  report.particle_steps_per_second =
      static_cast<double>(s.step - step_start) * s.particles.size() /
      std::chrono::duration<double>(end - shear_start).count();
  const Summary summary = point_summary(band, report.series, cn.viscosity, p.alpha);
  write_checkpoint(state_path(p), s, {}, {}, params);
  write_result(p, campaign_text, s, e.contact, report, summary, band, e.pipeline);
  std::filesystem::remove(checkpoint_path(p));
  return report;
}

}  // namespace densus
