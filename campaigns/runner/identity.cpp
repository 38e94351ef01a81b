#include "campaigns/runner/identity.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "campaigns/runner/keys.hpp"
#include "engine/io/parameters.hpp"
#include "engine/io/h5.hpp"

namespace densus::campaign {

namespace {
std::string comparable(const std::string& key, const std::string& value) {
  return key == "start_from" ? std::filesystem::path(value).filename().string() : value;
}
}  // namespace

std::string identity_text(const RunParams& p, const std::set<std::string>& explicit_keys) {
  std::set<std::string> keys = explicit_keys;
  keys.insert({"I_over_J", "inertial_number", "seed"});
  std::string text = "densus-run-identity-v1\n";
  for (const std::string& key : keys)
    if (!is_provenance_key(key)) text += key + "=" + comparable(key, get_param(p, key)) + "\n";
  return text;
}

std::string hash_id(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

ResultCheck check_result(const std::string& path, const RunParams& p) {
  ResultCheck r;
  auto no = [&r](const std::string& reason) {
    r.reason = reason;
    return r;
  };
  if (!std::filesystem::exists(path)) return no("no result yet");
  try {
    H5Reader h5(path);
    r.git_version = h5.attr_string("/", "git_version");
    if (h5.attr_int64("/", "complete") != 1) return no("result incomplete");
    const std::vector<std::string> stored = h5.attr_names("/parameters");
    const RunParams defaults;
    for (const ParamInfo& info : param_table()) {
      if (is_provenance_key(info.key)) continue;
      const std::string now = comparable(info.key, get_param(p, info.key));
      const bool there = std::find(stored.begin(), stored.end(), info.key) != stored.end();
      const std::string then = there ? comparable(info.key, h5.attr_string("/parameters", info.key))
                                     : get_param(defaults, info.key);
      if (then != now)
        return no("result has " + info.key + " = " + (there ? then : "(absent)") +
                  ", the point now wants " + now);
    }
  } catch (const std::exception& e) {
    return no(std::string("result unreadable (") + e.what() + ")");
  }
  r.reusable = true;
  return r;
}

std::optional<double> summary_phi(const std::string& path) {
  try {
    H5Reader h5(path);
    if (h5.exists("summary/phi")) return h5.attr_double("summary/phi", "mean");
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

}  // namespace densus::campaign
