#pragma once
// The campaign manifest: <dir>/manifest.tsv, one row per run (a phi search has one row per
// iterate), rewritten atomically whenever a run changes state, so it is current even after a
// kill. Columns:
//   id  point  iteration  I_over_J  inertial_number  K  phi_target  seed  status  phi
//   git_version  path  note
// K = J + alpha I^2 with the campaign's alpha; phi is /summary/phi/mean when known.
#include <string>
#include <vector>

#include "campaigns/runner/chain.hpp"

namespace densus::campaign {

/// Writes the manifest of the chains whose dir() is `dir`.
void write_manifest(const std::string& dir, const std::vector<Chain>& chains);

}  // namespace densus::campaign
