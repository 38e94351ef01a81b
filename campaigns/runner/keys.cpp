#include "campaigns/runner/keys.hpp"

#include <algorithm>
#include <stdexcept>

#include "engine/io/parameters.hpp"

namespace densus::campaign {

const std::vector<RunnerKey>& runner_keys() {
  static const std::vector<RunnerKey> table = {
      {"K", KeyType::real, true, "K = J + alpha I^2; I follows from I/J and alpha"},
      {"phi_target", KeyType::real, true, "find the I that gives this phi (secant on log I)"},
      {"tiers", KeyType::text_list, true, "tiers this entry belongs to (default: every tier)"},
      {"replicates", KeyType::integer, false, "runs with seeds seed, seed+1, ..."},
      {"phi_tolerance", KeyType::real, false, "phi search stops when |phi - target| <= this"},
      {"phi_max_runs", KeyType::integer, false, "phi search gives up after this many runs"},
      {"phi_slope", KeyType::real, false,
       "phi search: dphi/d ln I (< 0) assumed by its first step (default -0.02)"},
      {"continuation", KeyType::text, true,
       "\"higher_I\": each point of a grid starts from the final state of the grid's point at "
       "the next higher I (same seed and other settings); \"fresh\" (default): from a new "
       "packing"},
  };
  return table;
}

namespace {
/// The engine's type of `key`, from its own parameter table.
KeyType engine_type(const ParamInfo& p) {
  if (p.type == "text") return KeyType::text;
  return p.type == "real" ? KeyType::real : KeyType::integer;
}

std::size_t common_prefix(const std::string& a, const std::string& b) {
  std::size_t n = 0;
  while (n < a.size() && n < b.size() && a[n] == b[n]) ++n;
  return n;
}
}  // namespace

KeyInfo key_info(const std::string& key) {
  for (const RunnerKey& r : runner_keys())
    if (key == r.key) return {r.type, false, r.point_only};
  for (const ParamInfo& p : param_table())
    if (p.key == key) {
      const bool control = key == "I_over_J" || key == "inertial_number";
      return {engine_type(p), true, control};
    }
  return {};
}

// Ties in edit distance go to the longer common prefix: "mu" -> "mu_p", not "kn".
std::string nearest_of(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = SIZE_MAX, best_p = 0;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c), p = common_prefix(word, c);
    if (d < best_d || (d == best_d && p > best_p)) best = c, best_d = d, best_p = p;
  }
  return best;
}

std::string nearest_key(const std::string& key) {
  std::vector<std::string> all;
  for (const ParamInfo& p : param_table()) all.push_back(p.key);
  for (const RunnerKey& r : runner_keys()) all.push_back(r.key);
  return nearest_of(key, all);
}


}  // namespace densus::campaign
