#include "engine/observers/band_observer.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "engine/contact_forces.hpp"
#include "engine/fluid_profile.hpp"
#include "engine/observers/band_geometry.hpp"
#include "engine/scene.hpp"

namespace densus {

namespace {
constexpr double diameter = 1.0;  ///< the mean grain diameter d, the unit of length
constexpr double density = 1.0;   ///< rho, the unit of density

[[noreturn]] void refuse(const Scene& s, const std::string& what) {
  std::ostringstream m;
  m << "band observer, step " << s.step << ": " << what;
  throw std::runtime_error(m.str());
}

/// Range of bins [b0, b1] of width w from y_lo touched by [lo, hi], clamped to [0, n).
std::pair<long, long> bin_range(double lo, double hi, double y_lo, double w, long n) {
  return {std::max(0L, static_cast<long>(std::floor((lo - y_lo) / w))),
          std::min(n - 1, static_cast<long>(std::floor((hi - y_lo) / w)))};
}
}  // namespace

BandObserver::BandObserver(const BandParams& p) : params_(p) {
  if (!(std::isfinite(p.margin) && p.margin >= 0.0))
    throw std::invalid_argument("band observer: band_margin must be finite and >= 0");
  if (!std::isfinite(p.alpha)) throw std::invalid_argument("band observer: alpha must be finite");
  if (!(std::isfinite(p.viscosity) && p.viscosity >= 0.0))
    throw std::invalid_argument("band observer: viscosity must be finite and >= 0");
  if (p.n_profile_bins < 0)
    throw std::invalid_argument("band observer: n_profile_bins must be >= 0 (0 = one per d)");
  if (p.profile_block < 1)
    throw std::invalid_argument("band observer: profile_block must be >= 1");
}

std::size_t BandObserver::size() const {
  const auto it = series.find("phi");
  return it == series.end() ? 0 : it->second.size();
}

const std::map<std::string, std::string>& BandObserver::docs() {
  static const std::map<std::string, std::string> d = {
      {"time", "time of the sample [d sqrt(rho/P)]"},
      {"strain", "accumulated imposed strain at the sample [1]"},
      {"band_height", "h_b = H - 2 margin, height of the central band [d]"},
      {"phi", "volume fraction in the band: exact disk area inside it / (L_x h_b) [1]"},
      {"pressure", "P^p = sigma_yy of the band, kinetic + contact (+ extra pair terms) [P]"},
      {"shear_stress", "tau^p = -sigma_xy of the band (> 0 under the imposed shear) [P]"},
      {"sigma_xx", "sigma_xx of the band, compression positive [P]"},
      {"mu", "tau^p / P^p, per sample (0 when P^p <= 0) [1]"},
      {"shear_rate", "gamma_dot, slope of the mass-weighted line fit of v_x(y) in the band "
                     "[sqrt(P/rho)/d]"},
      {"inertial_number", "I = gamma_dot d sqrt(rho / P^p), signed with gamma_dot [1]"},
      {"viscous_number", "J = eta_f gamma_dot / P^p (0 when dry) [1]"},
      {"K", "K = J + alpha I^2, alpha from the run's parameters [1]"},
      {"stokes_number", "St = I^2/J = rho gamma_dot d^2 / eta_f; only when eta_f > 0 [1]"},
      {"contacts_per_grain", "contacts of the bulk grains centred in the band / their number "
                             "(rattlers included) [1]"},
      {"sliding_fraction", "sliding / all contacts whose contact point is in the band [1]"},
      {"pressure_kinetic", "kinetic part of P^p: sum m v'_y v'_y / (L_x h_b) [P]"},
      {"pressure_contact", "contact part of P^p (segment shares in the band) [P]"},
      {"shear_stress_kinetic", "kinetic part of tau^p: -sum m v'_x v'_y / (L_x h_b) [P]"},
      {"shear_stress_contact", "contact part of tau^p [P]"},
      {"fluid_shear_stress", "tau^f = eta_f (u_f(y1) - u_f(y0)) / h_b, the fluid's own shear "
                             "stress over the band (only with a fluid) [P]"},
  };
  return d;
}

std::string BandObserver::doc(const std::string& name) {
  const auto& d = docs();
  if (const auto it = d.find(name); it != d.end()) return it->second;
  for (const char* prefix : {"pressure_", "shear_stress_"}) {
    const std::string pre(prefix);
    if (name.rfind(pre, 0) == 0)
      return "part of " + std::string(pre == "pressure_" ? "P^p" : "tau^p") + " from the pair "
             "term '" + name.substr(pre.size()) + "' (segment shares in the band) [P]";
  }
  throw std::out_of_range("band observer: no series named '" + name + "'");
}

const std::map<std::string, std::string>& BandObserver::profile_docs() {
  static const std::map<std::string, std::string> d = {
      {"xi", "bin centre in the reduced height (y - y_b) / H [1]"},
      {"y", "bin centre above the bottom wall's grain centre line, xi <H> [d]"},
      {"phi", "exact area of all grains inside the bin / (L_x H / n) [1]"},
      {"u_p", "mass-weighted mean v_x of the bulk grains centred in the bin (0 if none ever "
              "was) [sqrt(P/rho)]"},
      {"sigma_xx", "sigma_xx of the bin: contact + pair terms + kinetic relative to the bin's "
                   "mean velocity [P]"},
      {"sigma_xy", "sigma_xy of the bin (= -tau, compression-positive convention) [P]"},
      {"sigma_yy", "sigma_yy of the bin [P]"},
      {"samples", "number of samples in the average [1]"},
  };
  return d;
}

void BandObserver::sample(const Scene& s, const ContactForces& contacts) {
  sample(s, contacts.pairs(), {});
}

void BandObserver::sample_fluid(const Scene& s, const FluidProfile& profile) {
  const double y0 = s.walls.bottom.y + params_.margin, y1 = s.walls.top.y - params_.margin;
  series["fluid_shear_stress"].push_back(params_.viscosity *
                                         (profile.velocity(y1) - profile.velocity(y0)) /
                                         (y1 - y0));
}

void BandObserver::sample(const Scene& s, const PairForces& contacts,
                          std::span<const NamedPairForces> extra) {
  const Particles& p = s.particles;
  const double lx = s.box.lx;
  const double yb = s.walls.bottom.y, yt = s.walls.top.y;
  const double y0 = yb + params_.margin, y1 = yt - params_.margin, hb = y1 - y0;
  if (!(hb >= 2.0 * diameter)) {
    std::ostringstream m;
    m << "the band is too thin: H = " << yt - yb << " with band_margin = " << params_.margin
      << " leaves h_b = " << hb << " < 2 d (lower band_margin or use a taller cell)";
    refuse(s, m.str());
  }
  const double area = lx * hb;
  auto in_band = [&](double y) { return y >= y0 && y < y1; };

  // Volume fraction: exact disk areas inside the band.
  double solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    solid += disk_strip_area(p.y[i], p.radius[i], y0, y1);

  // Mean flow: mass-weighted line v_x(y) and mean v_y of the bulk grains in the band.
  fit_y_.clear();
  fit_v_.clear();
  fit_w_.clear();
  double mass = 0.0, momentum_y = 0.0;
  for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) {
    if (!in_band(p.y[i])) continue;
    fit_y_.push_back(p.y[i]);
    fit_v_.push_back(p.vx[i]);
    fit_w_.push_back(p.mass[i]);
    mass += p.mass[i];
    momentum_y += p.mass[i] * p.vy[i];
  }
  if (fit_y_.size() < 2) refuse(s, "fewer than two bulk grains in the band");
  const LineFit flow = fit_line(fit_y_, fit_v_, fit_w_);
  const double mean_vy = momentum_y / mass;

  // Stress: kinetic part of the fluctuations, contact part, extra pair terms.
  StressTensor kinetic;
  for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) {
    if (!in_band(p.y[i])) continue;
    const double ux = p.vx[i] - flow.at(p.y[i]), uy = p.vy[i] - mean_vy;
    kinetic.xx += p.mass[i] * ux * ux;
    kinetic.xy += p.mass[i] * ux * uy;
    kinetic.yy += p.mass[i] * uy * uy;
  }
  kinetic.yx = kinetic.xy;
  StressTensor contact = pair_virial_in_strip(s, contacts, y0, y1);
  kinetic *= 1.0 / area;
  contact *= 1.0 / area;
  StressTensor total = kinetic;
  total += contact;
  std::vector<std::pair<std::string, StressTensor>> parts;
  for (const NamedPairForces& term : extra) {
    StressTensor part = pair_virial_in_strip(s, *term.pairs, y0, y1);
    part *= 1.0 / area;
    total += part;
    parts.emplace_back(std::string(term.name), part);
  }
  const double pressure = total.yy, shear_stress = -total.xy;
  // An instantaneous P^p <= 0 is a real sample when the band holds few contacts and the
  // dashpots pull (f_n = kn delta - beta_n v_n < 0 at the end of a collision; measured at
  // I ~ 0.3, 200 grains: 4-19 samples in 60000 at e = 0.5, 79-163 at e = 0.1). So it is kept:
  // phi, P, tau and gamma_dot enter the summary as ratios of means. Only its own ratios (mu,
  // I, J), undefined, are written as 0; the pressure series shows which samples they are.
  if (!std::isfinite(pressure)) {
    std::ostringstream m;
    m << "the band's confining stress P^p = " << pressure << " is not finite";
    refuse(s, m.str());
  }
  const bool ratios_defined = pressure > 0.0;

  // Contacts per bulk grain of the band, sliding share of the contacts in the band.
  std::size_t ends = 0, touching = 0, sliding = 0;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const std::uint32_t i = contacts.i[k], j = contacts.j[k];
    ends += (p.is_bulk(i) && in_band(p.y[i])) + (p.is_bulk(j) && in_band(p.y[j]));
    const double rx = s.box.wrap_dx(p.x[i] - p.x[j]), ry = p.y[i] - p.y[j];
    const double dist = std::sqrt(rx * rx + ry * ry);
    const double arm_j = p.radius[j] - 0.5 * (p.radius[i] + p.radius[j] - dist);
    if (!in_band(p.y[j] + arm_j * ry / dist)) continue;  // contact point
    ++touching;
    if (!contacts.sliding.empty()) sliding += contacts.sliding[k];
  }

  const double gamma_dot = flow.slope;
  const double inertial =
      ratios_defined ? gamma_dot * diameter * std::sqrt(density / pressure) : 0.0;
  const double viscous = ratios_defined ? params_.viscosity * gamma_dot / pressure : 0.0;
  auto put = [this](const std::string& name, double v) { series[name].push_back(v); };
  sample_profiles(s, contacts, extra);  // first: it reads the sample index from size()
  put("time", s.time);
  put("strain", s.strain);
  put("band_height", hb);
  put("phi", solid / area);
  put("pressure", pressure);
  put("shear_stress", shear_stress);
  put("sigma_xx", total.xx);
  put("mu", ratios_defined ? shear_stress / pressure : 0.0);
  put("shear_rate", gamma_dot);
  put("inertial_number", inertial);
  put("viscous_number", viscous);
  put("K", viscous + params_.alpha * inertial * inertial);
  if (params_.viscosity > 0.0)
    put("stokes_number", density * gamma_dot * diameter * diameter / params_.viscosity);
  put("contacts_per_grain", static_cast<double>(ends) / static_cast<double>(fit_y_.size()));
  put("sliding_fraction", touching ? static_cast<double>(sliding) / touching : 0.0);
  put("pressure_kinetic", kinetic.yy);
  put("pressure_contact", contact.yy);
  put("shear_stress_kinetic", -kinetic.xy);
  put("shear_stress_contact", -contact.xy);
  for (const auto& [name, part] : parts) {
    put("pressure_" + name, part.yy);
    put("shear_stress_" + name, -part.xy);
  }
}

void BandObserver::sample_profiles(const Scene& s, const PairForces& contacts,
                                   std::span<const NamedPairForces> extra) {
  const Particles& p = s.particles;
  const double yb = s.walls.bottom.y, gap = s.walls.gap();
  if (n_bins == 0)
    n_bins = params_.n_profile_bins > 0
                 ? params_.n_profile_bins
                 : std::max(1, static_cast<int>(std::lround(gap / diameter)));
  const long n = n_bins;
  const double w = gap / n, bin_area = s.box.lx * w;
  if (profile_blocks.empty() ||
      profile_blocks.back().samples == static_cast<std::size_t>(params_.profile_block)) {
    ProfileBlock b;
    b.first_sample = size();
    for (auto* v : {&b.phi, &b.mass, &b.momentum, &b.sigma_xx, &b.sigma_xy, &b.sigma_yy})
      v->assign(n, 0.0);
    profile_blocks.push_back(std::move(b));
  }
  ProfileBlock& block = profile_blocks.back();

  // Volume fraction: each disk's exact area in the few bins it spans.
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    const auto [b0, b1] = bin_range(p.y[i] - r, p.y[i] + r, yb, w, n);
    for (long b = b0; b <= b1; ++b)
      block.phi[b] += disk_strip_area(p.y[i], r, yb + b * w, yb + (b + 1) * w) / bin_area;
  }

  // Mean velocity of each bin (bulk grains by centre), then the kinetic stress about it.
  std::vector<double> m(n, 0.0), mx(n, 0.0), my(n, 0.0);
  auto bin_of = [&](double y) { return static_cast<long>(std::floor((y - yb) / w)); };
  for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) {
    const long b = bin_of(p.y[i]);
    if (b < 0 || b >= n) continue;
    m[b] += p.mass[i];
    mx[b] += p.mass[i] * p.vx[i];
    my[b] += p.mass[i] * p.vy[i];
  }
  bin_stress_.assign(n, StressTensor{});
  for (std::size_t i = p.bulk_begin; i < p.bulk_end; ++i) {
    const long b = bin_of(p.y[i]);
    if (b < 0 || b >= n) continue;
    const double ux = p.vx[i] - mx[b] / m[b], uy = p.vy[i] - my[b] / m[b];
    bin_stress_[b].xx += p.mass[i] * ux * ux;
    bin_stress_[b].xy += p.mass[i] * ux * uy;
    bin_stress_[b].yy += p.mass[i] * uy * uy;
  }
  add_pair_virial_in_bins(s, contacts, yb, w, bin_stress_);
  for (const NamedPairForces& term : extra)
    add_pair_virial_in_bins(s, *term.pairs, yb, w, bin_stress_);
  for (long b = 0; b < n; ++b) {
    block.mass[b] += m[b];
    block.momentum[b] += mx[b];
    block.sigma_xx[b] += bin_stress_[b].xx / bin_area;
    block.sigma_xy[b] += bin_stress_[b].xy / bin_area;
    block.sigma_yy[b] += bin_stress_[b].yy / bin_area;
  }
  block.gap += gap;
  ++block.samples;
}

std::map<std::string, std::vector<double>> BandObserver::profiles(
    std::size_t first_sample) const {
  std::map<std::string, std::vector<double>> out;
  if (n_bins == 0) return out;
  const std::size_t n = n_bins;
  std::vector<double> phi(n, 0.0), mass(n, 0.0), momentum(n, 0.0), sxx(n, 0.0), sxy(n, 0.0),
      syy(n, 0.0);
  double gap = 0.0;
  std::size_t samples = 0;
  for (const ProfileBlock& b : profile_blocks) {
    if (b.first_sample < first_sample) continue;
    for (std::size_t k = 0; k < n; ++k) {
      phi[k] += b.phi[k];
      mass[k] += b.mass[k];
      momentum[k] += b.momentum[k];
      sxx[k] += b.sigma_xx[k];
      sxy[k] += b.sigma_xy[k];
      syy[k] += b.sigma_yy[k];
    }
    gap += b.gap;
    samples += b.samples;
  }
  out["samples"] = {static_cast<double>(samples)};
  if (samples == 0) return out;
  const double inv = 1.0 / static_cast<double>(samples);
  std::vector<double> xi(n), y(n), u(n);
  for (std::size_t k = 0; k < n; ++k) {
    xi[k] = (k + 0.5) / static_cast<double>(n);
    y[k] = xi[k] * gap * inv;
    u[k] = mass[k] > 0.0 ? momentum[k] / mass[k] : 0.0;
    phi[k] *= inv;
    sxx[k] *= inv;
    sxy[k] *= inv;
    syy[k] *= inv;
  }
  out["xi"] = std::move(xi);
  out["y"] = std::move(y);
  out["u_p"] = std::move(u);
  out["phi"] = std::move(phi);
  out["sigma_xx"] = std::move(sxx);
  out["sigma_xy"] = std::move(sxy);
  out["sigma_yy"] = std::move(syy);
  return out;
}

}  // namespace densus
