#pragma once
// The keys a campaign file may use: every key of the engine's own parameter table
// (engine/io/parameters.hpp, so a key added to the engine is accepted here at once) plus the
// few keys the runner consumes itself (control numbers and search settings).
#include <string>
#include <vector>

namespace densus::campaign {

enum class KeyType { real, integer, text, text_list, unknown };

struct KeyInfo {
  KeyType type = KeyType::unknown;
  bool engine = false;      ///< passed to densus_run
  bool point_only = false;  ///< only in [[points]] / [[grids]] (the control numbers)
};

/// What `key` is; type unknown if neither the engine nor the runner knows it.
KeyInfo key_info(const std::string& key);
/// The valid key nearest to `key` (edit distance), for "did you mean" messages.
std::string nearest_key(const std::string& key);
/// The nearest of `candidates`.
std::string nearest_of(const std::string& word, const std::vector<std::string>& candidates);

// Keys that do not change a run's result (never part of its identity): the engine's
// densus::is_provenance_key (engine/io/parameters.hpp).

/// The runner's own keys, with their meaning (for the README and --help).
struct RunnerKey {
  const char* key;
  KeyType type;
  bool point_only;
  const char* doc;
};
const std::vector<RunnerKey>& runner_keys();

}  // namespace densus::campaign
