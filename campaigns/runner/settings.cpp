#include "campaigns/runner/settings.hpp"

namespace densus::campaign {

void Errors::add(const std::string& file, int line, const std::string& key,
                 const std::string& what) {
  // Appends piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
  std::string s = file;
  if (line > 0) s.append(":").append(std::to_string(line));
  s.append(": ");
  if (!key.empty()) s.append("'").append(key).append("': ");
  lines_.push_back(s.append(what));
}

void Errors::throw_if_any() const {
  if (lines_.empty()) return;
  std::string all;
  for (const std::string& l : lines_) all += (all.empty() ? "" : "\n") + l;
  throw InputError(all);
}

}  // namespace densus::campaign
