#pragma once
// Reading a campaign file (TOML). The layout:
//
//   [defaults]            engine keys (and replicates, phi_tolerance, phi_max_runs)
//   [tiers.quick]         the same keys, overriding [defaults] in that tier
//   [tiers.paper]
//   [[points]]            one point: I_over_J and one of inertial_number, K, phi_target, plus
//                         overrides; `tiers = ["paper"]` restricts it to some tiers
//   [[grids]]             like a point, but every array is an axis: the grid is the product
//
// Precedence: defaults < tier < point. Control numbers (I_over_J, inertial_number, K,
// phi_target) belong to points and grids only. Unknown keys, wrong types and unknown tiers are
// errors that name the file, the line and the key; every error in the file is reported.
#include <string>

#include "campaigns/runner/settings.hpp"

namespace densus::campaign {

/// Parses `file` and keeps the points of `tier`. Throws InputError.
Campaign parse_campaign(const std::string& file, const std::string& tier);

/// The same from text already read (`file` only names it in messages).
Campaign parse_campaign_text(const std::string& text, const std::string& file,
                             const std::string& tier);

}  // namespace densus::campaign
