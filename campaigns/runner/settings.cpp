#include "campaigns/runner/settings.hpp"

#include <cstdio>

namespace densus::campaign {

namespace {
/// `text` with control characters as \xNN: a key read from the file may hold a newline or a
/// NUL (TOML escapes in quoted keys), which would split the problem's line or cut what().
std::string printable(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) {
      out += c;
      continue;
    }
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
    out += buf;
  }
  return out;
}
}  // namespace

void Errors::add(const std::string& file, int line, const std::string& key,
                 const std::string& what) {
  // Appends piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
  std::string s = file;
  if (line > 0) s.append(":").append(std::to_string(line));
  s.append(": ");
  if (!key.empty()) s.append("'").append(printable(key)).append("': ");
  lines_.push_back(s.append(printable(what)));
}

void Errors::throw_if_any() const {
  if (lines_.empty()) return;
  std::string all;
  for (const std::string& l : lines_) all += (all.empty() ? "" : "\n") + l;
  throw InputError(all);
}

}  // namespace densus::campaign
