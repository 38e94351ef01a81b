#include "engine/io/parameters.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <variant>

namespace densus {

namespace {
using Member = std::variant<double RunParams::*, std::int64_t RunParams::*,
                            std::string RunParams::*>;
struct Row {
  ParamInfo info;
  Member member;
};

const std::vector<Row>& rows() {
  static const std::vector<Row> table = {
      {{"I_over_J", "1", "rescaled pressure sqrt(rho P) d / eta_f; 0 = dry grains"},
       &RunParams::I_over_J},
      {{"inertial_number", "1", "I = gamma_dot d sqrt(rho/P), the imposed V/H"},
       &RunParams::inertial_number},
      {{"n_grains", "1", "bulk grains, diameters uniform in [0.5, 1.5]"}, &RunParams::n_grains},
      {{"aspect", "1", "initial gap / period L_x"}, &RunParams::aspect},
      {{"wall_mass_factor", "1", "top wall mass / mass of its grains"},
       &RunParams::wall_mass_factor},
      {{"skin", "d", "neighbour-list skin"}, &RunParams::skin},
      {{"seed", "1", "random seed of the packing"}, &RunParams::seed},
      {{"kn", "P", "normal contact stiffness (kt = kn/2)"}, &RunParams::kn},
      {{"restitution", "1", "e of two mean grains, sets beta_n (beta_t = beta_n/sqrt 2)"},
       &RunParams::restitution},
      {{"mu_p", "1", "Coulomb friction between grains"}, &RunParams::mu_p},
      {{"dt_fraction", "1", "time step / smallest binary contact time"},
       &RunParams::dt_fraction},
      {{"profile_every", "steps", "fluid profile re-solved every this many steps (paper: 200)"},
       &RunParams::profile_every},
      {{"profile_memory", "profiles", "profile used = mean of this many solves (paper: 1e4)"},
       &RunParams::profile_memory},
      {{"n_slabs", "1", "slabs of the fluid grid; 0 = one per third of a diameter"},
       &RunParams::n_slabs},
      {{"stokes_size_factor", "0/1", "1: drag 3 pi eta d_i; 0: the paper's 3 pi eta"},
       &RunParams::stokes_size_factor},
      {{"archimedes", "0/1", "1: Archimedes phi/(1 - phi) f_drag (paper); 0: drag alone"},
       &RunParams::archimedes},
      {{"archimedes_phi", "1", "phi of the factor 1/(1 - phi); 0 = local phi(y), the paper's"},
       &RunParams::archimedes_phi},
      {{"archimedes_sphere_volume", "0/1",
        "1: the local phi of that factor as spheres' volume fraction, 0: area fraction"},
       &RunParams::archimedes_sphere_volume},
      {{"fluid_viscosity_factor", "1",
        "viscosity of the fluid profile / eta_f of the drag; 1 = the paper's single fluid"},
       &RunParams::fluid_viscosity_factor},
      {{"alpha", "1", "used only to form K = J + alpha I^2"}, &RunParams::alpha},
      {{"band_margin", "d", "the central band keeps this far from each wall's grain line"},
       &RunParams::band_margin},
      {{"lubrication", "0/1", "1: lubrication films between grains (needs I_over_J > 0)"},
       &RunParams::lubrication},
      {{"lubrication_delta", "d", "regularisation length of the films"},
       &RunParams::lubrication_delta},
      {{"dilation_strain", "1",
        "strain sheared before measuring, fluid following the gap's dilation; 0 = none"},
       &RunParams::dilation_strain},
      {{"strain", "1", "strain cap after the start of shear"}, &RunParams::strain},
      {{"sample_strain", "1", "strain between two samples of the time series"},
       &RunParams::sample_strain},
      {{"target_mu_err", "1", "stop when stderr(mu) and stderr(phi) reach targets; 0 = cap"},
       &RunParams::target_mu_err},
      {{"target_phi_err", "1", "target standard error of phi (see target_mu_err)"},
       &RunParams::target_phi_err},
      {{"check_strain", "1", "strain between two evaluations of the stop rule"},
       &RunParams::check_strain},
      {{"checkpoint_seconds", "s", "wall-clock time between two checkpoints"},
       &RunParams::checkpoint_seconds},
      {{"start_from", "path", "start from this point's final state (.state.h5); empty = fresh"},
       &RunParams::start_from},
      {{"output", "path", "result file (HDF5)"}, &RunParams::output},
      {{"threads", "1",
        "threads of a step, used from 16000 particles on (campaigns: 1, one process a point)"},
       &RunParams::threads},
  };
  return table;
}

const Row& row(const std::string& key) {
  for (const Row& r : rows())
    if (r.info.key == key) return r;
  throw std::invalid_argument("unknown parameter '" + key + "' (did you mean '" +
                              nearest_key(key) + "'?)");
}

template <class T>
T parse_number(const std::string& key, const std::string& text) {
  T value{};
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end)
    throw std::invalid_argument("parameter '" + key + "': '" + text + "' is not a valid " +
                                (std::is_same_v<T, double> ? "number" : "integer"));
  return value;
}
}  // namespace

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return d[b.size()];
}

const std::vector<ParamInfo>& param_table() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> v;
    for (const Row& r : rows()) {
      v.push_back(r.info);
      v.back().type = std::visit(
          [](auto member) -> std::string {
            using T = std::remove_cvref_t<decltype(RunParams{}.*member)>;
            if constexpr (std::is_same_v<T, double>) return "real";
            if constexpr (std::is_same_v<T, std::int64_t>) return "integer";
            return "text";
          },
          r.member);
    }
    return v;
  }();
  return infos;
}

bool is_provenance_key(const std::string& key) {
  return key == "output" || key == "checkpoint_seconds";
}

std::string nearest_key(const std::string& key) {
  const Row* best = &rows().front();
  for (const Row& r : rows())
    if (edit_distance(key, r.info.key) < edit_distance(key, best->info.key)) best = &r;
  return best->info.key;
}

void set_param(RunParams& p, const std::string& key, const std::string& value) {
  std::visit(
      [&](auto member) {
        using T = std::remove_cvref_t<decltype(p.*member)>;
        if constexpr (std::is_same_v<T, std::string>)
          p.*member = value;
        else
          p.*member = parse_number<T>(key, value);
      },
      row(key).member);
}

std::string get_param(const RunParams& p, const std::string& key) {
  return std::visit(
      [&](auto member) -> std::string {
        using T = std::remove_cvref_t<decltype(p.*member)>;
        if constexpr (std::is_same_v<T, std::string>)
          return p.*member;
        else {
          char buf[64];
          auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, p.*member);
          return std::string(buf, ptr);
        }
      },
      row(key).member);
}

void validate(const RunParams& p) {
  auto require = [](bool ok, const std::string& key, const std::string& what) {
    if (!ok) throw std::invalid_argument("parameter '" + key + "': " + what);
  };
  // inf passes most of the range checks below, and a run with kn, strain or
  // checkpoint_seconds = inf never ends (campaign files refuse non-finite numbers too).
  for (const Row& r : rows())
    if (const auto* member = std::get_if<double RunParams::*>(&r.member))
      require(std::isfinite(p.**member), r.info.key, "must be finite");
  require(std::isfinite(p.I_over_J) && p.I_over_J >= 0.0, "I_over_J",
          "must be >= 0 (0 = dry)");
  require(p.inertial_number > 0.0 && p.inertial_number < 10.0, "inertial_number",
          "must lie in (0, 10)");
  require(p.n_grains >= 16, "n_grains", "must be >= 16");
  require(p.aspect > 0.0, "aspect", "must be > 0");
  require(p.wall_mass_factor > 0.0, "wall_mass_factor", "must be > 0");
  require(p.skin > 0.0 && p.skin < 1.0, "skin", "must lie in (0, 1)");
  require(p.kn > 0.0, "kn", "must be > 0");
  require(p.restitution > 0.0 && p.restitution <= 1.0, "restitution", "must lie in (0, 1]");
  require(p.mu_p >= 0.0, "mu_p", "must be >= 0");
  require(p.dt_fraction > 0.0 && p.dt_fraction <= 0.2, "dt_fraction",
          "must lie in (0, 0.2]: Verlet is unstable beyond 0.64 t_c, inaccurate beyond 0.2");
  require(p.profile_every >= 1, "profile_every", "must be >= 1");
  require(p.profile_memory >= 1, "profile_memory", "must be >= 1");
  require(p.n_slabs >= 0, "n_slabs", "must be >= 0");
  // Upper bounds: what the engine allocates must fit (grains; slabs x memory for the fluid
  // profile), and the fluid's counts are ints, which must not wrap.
  require(p.n_grains <= 10'000'000, "n_grains", "must be <= 1e7");
  require(p.profile_every <= 1'000'000'000, "profile_every", "must be <= 1e9");
  require(p.profile_memory <= 1'000'000, "profile_memory", "must be <= 1e6");
  require(p.n_slabs <= 100'000, "n_slabs", "must be <= 1e5");
  require(p.stokes_size_factor == 0 || p.stokes_size_factor == 1, "stokes_size_factor",
          "must be 0 or 1");
  require(p.archimedes == 0 || p.archimedes == 1, "archimedes", "must be 0 or 1");
  require(p.archimedes_phi >= 0.0 && p.archimedes_phi < 1.0, "archimedes_phi",
          "must be in [0, 1) (0: the local phi)");
  require(p.archimedes_sphere_volume == 0 || p.archimedes_sphere_volume == 1,
          "archimedes_sphere_volume", "must be 0 or 1");
  require(p.fluid_viscosity_factor > 0.0, "fluid_viscosity_factor", "must be > 0");
  require(p.strain > 0.0, "strain", "must be > 0");
  require(p.dilation_strain >= 0.0 && std::isfinite(p.dilation_strain), "dilation_strain",
          "must be finite and >= 0");
  require(p.sample_strain > 0.0 && p.sample_strain <= p.strain, "sample_strain",
          "must lie in (0, strain]");
  require(p.lubrication == 0 || p.lubrication == 1, "lubrication", "must be 0 or 1");
  require(p.lubrication == 0 || p.I_over_J > 0.0, "lubrication",
          "needs a fluid (I_over_J > 0; I_over_J = 0 means dry)");
  require(p.lubrication_delta > 0.0, "lubrication_delta", "must be > 0");
  require(p.alpha >= 0.0, "alpha", "must be >= 0");
  require(p.band_margin >= 0.0, "band_margin", "must be >= 0");
  {
    // Expected gap at phi ~ 0.8: the central band must keep at least 2 d.
    const double lx = std::sqrt(p.n_grains * 0.25 * 3.14159265358979 * 13.0 / 12.0 /
                                (0.8 * p.aspect));
    require(p.aspect * lx - 2.0 * p.band_margin >= 2.0, "n_grains",
            "too few grains for the central band: expected gap " + std::to_string(p.aspect * lx) +
                " d leaves less than 2 d between the two band_margin = " +
                std::to_string(p.band_margin) + " d strips");
  }
  require(p.target_mu_err >= 0.0, "target_mu_err", "must be >= 0");
  require(p.target_phi_err >= 0.0, "target_phi_err", "must be >= 0");
  require(p.check_strain > 0.0, "check_strain", "must be > 0");
  require(p.checkpoint_seconds > 0.0, "checkpoint_seconds", "must be > 0");
  require(!p.output.empty(), "output", "must not be empty");
  require(p.threads >= 1 && p.threads <= 256, "threads", "must lie in [1, 256]");
}

ControlNumbers control_numbers(const RunParams& p) {
  return {p.I_over_J > 0.0 ? 1.0 / p.I_over_J : 0.0, p.inertial_number};
}

}  // namespace densus
