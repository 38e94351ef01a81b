#include "campaigns/runner/point.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "campaigns/runner/identity.hpp"
#include "campaigns/runner/keys.hpp"
#include "engine/contact_luding.hpp"
#include "engine/integrator.hpp"

namespace densus::campaign {

double inertial_from_K(double K, double I_over_J, double alpha) {
  if (I_over_J == 0.0) return alpha > 0.0 ? std::sqrt(K / alpha) : 0.0;
  const double inv = 1.0 / I_over_J;
  return 2.0 * K / (inv + std::sqrt(inv * inv + 4.0 * alpha * K));
}

double K_of(double inertial_number, double I_over_J, double alpha) {
  const double J = I_over_J > 0.0 ? inertial_number / I_over_J : 0.0;
  return J + alpha * inertial_number * inertial_number;
}

double sheared_strain(const RunParams& p) {
  return (p.I_over_J > 0.0 ? p.dilation_strain : 0.0) + p.strain;
}

double estimated_particle_steps(const RunParams& p) {
  const LudingParams c = luding_from_restitution(p.kn, p.restitution, p.mu_p);
  const double dt = contact_limited_dt(c, 0.5, p.dt_fraction);
  return static_cast<double>(p.n_grains) * sheared_strain(p) / (p.inertial_number * dt);
}

double estimated_seconds(const RunParams& p, const StepCosts& costs) {
  return estimated_particle_steps(p) * costs.cap_share(p) * costs.of(p) * 1e-9;
}

namespace {

/// "parameter 'key': what" (the engine's messages) -> key and what.
std::pair<std::string, std::string> split_engine_message(const std::string& m) {
  const std::string tag = "parameter '";
  const auto a = m.find(tag);
  if (a == std::string::npos) return {"", m};
  const auto b = m.find('\'', a + tag.size());
  if (b == std::string::npos) return {"", m};
  std::string what = m.substr(b + 1);
  if (what.rfind(": ", 0) == 0) what = what.substr(2);
  return {m.substr(a + tag.size(), b - a - tag.size()), what};
}

// Counts a campaign may ask for (replicates, phi_max_runs; runs in all): far above any real
// campaign, far below what would not fit in memory.
constexpr double max_count = 1000, max_runs = 1e5;

/// The value of a runner key (the parser's canonical number text) or `fallback`. strtod, not
/// stod: stod throws on a subnormal such as 1e-320, which is a valid number here.
double number(const Settings& s, const std::string& key, double fallback) {
  auto it = s.find(key);
  return it == s.end() ? fallback : std::strtod(it->second.text.c_str(), nullptr);
}

class Resolver {
 public:
  Errors errors;

  /// One spec -> its replicates (nothing if the spec is bad).
  std::vector<Point> resolve(const PointSpec& spec) {
    Point pt;
    pt.file = spec.file;
    pt.label = spec.label;
    pt.line = spec.line;
    const Settings& s = spec.settings;
    // Records a problem at the line of `key` (or of the point) and drops the point.
    auto bad = [&](const std::string& key, const std::string& what) {
      auto it = s.find(key);
      errors.add(spec.file, it != s.end() ? it->second.line : spec.line, key,
                 what + "; in " + spec.label);
      return std::vector<Point>{};
    };
    bool ok = true;
    for (const auto& [key, setting] : s) {
      if (!key_info(key).engine) continue;
      try {
        set_param(pt.params, key, setting.text);
        pt.explicit_keys.insert(key);
      } catch (const std::invalid_argument& e) {
        bad(key, split_engine_message(e.what()).second);
        ok = false;
      }
    }
    if (!ok) return {};

    const bool has_I = s.count("inertial_number"), has_K = s.count("K"),
               has_phi = s.count("phi_target");
    if (!s.count("I_over_J")) return bad("I_over_J", "a point needs I_over_J (0 = dry)");
    if (has_phi) {
      pt.control = Control::phi_target;
      if (has_I && has_K)
        return bad("K", "a phi_target point starts from inertial_number or K, not both");
    } else if (has_I + has_K != 1) {
      return bad("", "a point needs exactly one of inertial_number, K, phi_target");
    } else {
      pt.control = has_K ? Control::K : Control::inertial_number;
    }
    if (has_K) {
      if (!s.count("alpha"))  // the engine's default alpha is a placeholder, not the paper's
        return bad("K", "needs alpha to give I (e.g. alpha = 1 in [defaults])");
      pt.K = number(s, "K", 0.0);
      if (!(pt.K > 0.0)) return bad("K", "must be > 0");
      pt.params.inertial_number = inertial_from_K(pt.K, pt.params.I_over_J, pt.params.alpha);
      if (!(pt.params.inertial_number > 0.0))
        return bad("K", "no I solves K = J + alpha I^2 for a dry point with alpha = 0");
      if (pt.control == Control::phi_target) pt.K = 0.0;  // only the start
    } else if (has_phi && !has_I) {
      pt.params.inertial_number = 0.01;
    }
    if (has_phi) {
      pt.phi_target = number(s, "phi_target", 0.0);
      if (!(pt.phi_target > 0.0 && pt.phi_target < 1.0))
        return bad("phi_target", "must lie in (0, 1)");
    }
    if (auto c = s.find("continuation"); c != s.end()) {
      if (c->second.text != "higher_I" && c->second.text != "fresh")
        return bad("continuation",
                   "must be \"higher_I\" or \"fresh\", not \"" + c->second.text + "\"");
      pt.continues_from_higher_I = c->second.text == "higher_I";
      if (pt.continues_from_higher_I && has_phi)
        return bad("continuation", "a phi_target search already continues its own iterates");
      if (pt.continues_from_higher_I && spec.label.rfind("[[grids]]", 0) != 0)
        return bad("continuation", "only a [[grids]] entry has points to continue from");
    }
    pt.phi_tolerance = number(s, "phi_tolerance", pt.phi_tolerance);
    pt.phi_slope = number(s, "phi_slope", pt.phi_slope);
    if (!(pt.phi_slope < 0.0 && pt.phi_slope > -1.0))
      return bad("phi_slope", "must lie in (-1, 0): phi falls as I grows");
    const double max_search = number(s, "phi_max_runs", pt.phi_max_runs);
    const double replicates_given = number(s, "replicates", 1);
    if (!(pt.phi_tolerance > 0.0)) return bad("phi_tolerance", "must be > 0");
    if (max_search < 1) return bad("phi_max_runs", "must be >= 1");
    if (max_search > max_count) return bad("phi_max_runs", "must be <= 1000");
    if (replicates_given < 1) return bad("replicates", "must be >= 1");
    if (replicates_given > max_count) return bad("replicates", "must be <= 1000");
    pt.phi_max_runs = static_cast<int>(max_search);  // in range: the casts are exact
    const int replicates = static_cast<int>(replicates_given);
    if (pt.params.seed > std::numeric_limits<std::int64_t>::max() - (replicates - 1))
      return bad("replicates", "seed + replicates - 1 exceeds the largest seed (2^63 - 1)");

    pt.params.output = "check.h5";  // chosen per run later; validate() wants one
    try {
      validate(pt.params);
    } catch (const std::invalid_argument& e) {
      auto [key, what] = split_engine_message(e.what());
      if (key == "inertial_number" && has_K && !has_I)
        return bad("K",
                   "gives I = " + std::to_string(pt.params.inertial_number) + ", but I " + what);
      return bad(key, what);
    }
    std::vector<Point> out;
    for (int r = 0; r < replicates; ++r) {
      Point p = pt;
      p.replicate = r;
      p.params.seed += r;
      out.push_back(std::move(p));
    }
    return out;
  }
};

/// The point's run identity with its I left out (at the default).
std::string identity_without_I(const Point& p) {
  RunParams q = p.params;
  q.inertial_number = RunParams{}.inertial_number;
  return identity_text(q, p.explicit_keys);
}

/// What makes two points of one file the same: their run identity, or for a search its target.
std::string duplicate_key(const Point& p) {
  if (p.control == Control::phi_target)  // the start of a search does not matter; its target does
    return p.file + "\n" + identity_without_I(p) + "phi_target=" + std::to_string(p.phi_target);
  return p.file + "\n" + identity_text(p.params, p.explicit_keys);
}
}  // namespace

std::string continuation_sequence(const Point& p) {
  return p.file + ":" + std::to_string(p.line) + "\n" + identity_without_I(p);
}

std::vector<Point> resolve_points(const std::vector<Campaign>& campaigns) {
  Resolver resolver;
  double runs = 0.0;  // counted before any is built (replicates clamped; checked below)
  for (const Campaign& c : campaigns) {
    for (const PointSpec& spec : c.points)
      runs += std::clamp(number(spec.settings, "replicates", 1), 1.0, max_count);
    if (runs > max_runs) {
      resolver.errors.add(c.file, 0, "",
                          "the campaigns give " + std::to_string(static_cast<long long>(runs)) +
                              " runs with their replicates; at most 100000 at once");
      resolver.errors.throw_if_any();
    }
  }
  std::vector<Point> all;
  for (const Campaign& c : campaigns)
    for (const PointSpec& spec : c.points)
      for (Point& p : resolver.resolve(spec)) all.push_back(std::move(p));
  // A continued point is another run than the fresh one of the same parameters: it starts from
  // the state of the next higher I of its sequence (link_continuations). The highest I of a
  // sequence starts fresh, and is the fresh point's run.
  std::map<std::string, std::set<double>> sequence_I;
  for (const Point& p : all)
    if (p.continues_from_higher_I)
      sequence_I[continuation_sequence(p)].insert(p.params.inertial_number);
  std::map<std::string, const Point*> seen;
  for (const Point& p : all) {
    std::string key = duplicate_key(p);
    if (p.continues_from_higher_I) {
      const std::set<double>& I = sequence_I[continuation_sequence(p)];
      if (const auto above = I.upper_bound(p.params.inertial_number); above != I.end())
        key += "\ncontinues from I=" + std::to_string(*above);
    }
    auto [it, fresh] = seen.emplace(key, &p);
    if (!fresh)
      resolver.errors.add(p.file, p.line, "",
                          "duplicate point: " + p.label + " (seed " +
                              std::to_string(p.params.seed) + ") is the same as " +
                              it->second->label + " at " + it->second->file + ":" +
                              std::to_string(it->second->line));
  }
  resolver.errors.throw_if_any();
  return all;
}

}  // namespace densus::campaign
