#pragma once
// The identity of a run, and whether a result on disk can stand for it.
//
// id = FNV-1a 64 of "key=value" lines, sorted, for every engine key the campaign sets (after
// resolution: the control numbers I_over_J and inertial_number and the seed are always in),
// minus the provenance keys (output, checkpoint_seconds); start_from enters by its file name
// (the source point's id), not its directory. So:
//   - changing a value in the campaign changes the id of the points it touches, and only those
//     run again (the old file stays, nothing is overwritten);
//   - a result is reused only if it is complete (attr complete = 1) and every parameter it
//     records equals what would be passed now; a key absent from an older file must be at its
//     current default. So a changed engine default reruns the points that relied on it, and a
//     new engine key (at a default that keeps the old behaviour) reruns nothing;
//   - the engine's git version is recorded (manifest) but not part of the identity: a new
//     commit reuses old results. Use a fresh --results directory to redo everything.
#include <optional>
#include <set>
#include <string>

#include "engine/io/parameters.hpp"

namespace densus::campaign {

/// The canonical text that is hashed.
std::string identity_text(const RunParams& p, const std::set<std::string>& explicit_keys);
/// 16 hex digits of FNV-1a 64 of `text`.
std::string hash_id(const std::string& text);

struct ResultCheck {
  bool reusable = false;
  std::string reason;       ///< why not, for the log ("no result", "kn is 1000 there, ...")
  std::string git_version;  ///< of the file, when readable
};
/// Can the file `path` stand for a run of `p`?
ResultCheck check_result(const std::string& path, const RunParams& p);

/// /summary/phi/mean of a result (phi of the central band); nullopt if it is not there. The
/// whole-cell phi_cell is not a stand-in: it includes the wall layers and sits ~0.04 lower.
std::optional<double> summary_phi(const std::string& path);

}  // namespace densus::campaign
