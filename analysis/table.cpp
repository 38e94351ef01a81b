#include "analysis/table.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <sstream>

namespace densus::analysis {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \r\n");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split_tabs(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const auto tab = line.find('\t', start);
    fields.emplace_back(
        trim(line.substr(start, tab == std::string_view::npos ? tab : tab - start)));
    if (tab == std::string_view::npos) break;
    start = tab + 1;
  }
  return fields;
}

bool is_skipped(std::string_view line) {
  const auto t = trim(line);
  return t.empty() || t.front() == '#';
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : " ") + n;
  return out;
}

}  // namespace

bool parse_finite_double(std::string_view text, double& value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

std::string format_number(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::string("nan");
}

void write_table(const std::string& path, const std::vector<std::string>& comments,
                 const std::vector<std::string>& header,
                 const std::vector<std::vector<std::string>>& rows) {
  std::ofstream out(path);
  if (!out) throw TableError(path + ": cannot open table for writing");
  const auto write_row = [&out](const std::vector<std::string>& fields) {
    for (std::size_t c = 0; c < fields.size(); ++c) out << (c ? "\t" : "") << fields[c];
    out << '\n';
  };
  for (const auto& c : comments) out << "# " << c << '\n';
  write_row(header);
  for (const auto& r : rows) {
    if (r.size() != header.size())
      throw TableError(path + ": internal error: a row of " + std::to_string(r.size()) +
                       " fields under a header of " + std::to_string(header.size()));
    write_row(r);
  }
  out.close();
  if (!out) throw TableError(path + ": write failed");
}

Table Table::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TableError(path + ": cannot open table for reading");
  return parse(in, path);
}

Table Table::parse(std::istream& in, const std::string& source) {
  Table t;
  t.source_ = source;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (is_skipped(line)) continue;
    auto fields = split_tabs(line);
    if (t.names_.empty()) {
      if (fields.size() == 1 && fields[0].find(' ') != std::string::npos)
        throw TableError(source + ":" + std::to_string(number) +
                         ": header has no tab; columns must be tab-separated");
      for (std::size_t c = 0; c < fields.size(); ++c) {
        if (fields[c].empty())
          throw TableError(source + ":" + std::to_string(number) + ": header column " +
                           std::to_string(c + 1) + " has no name");
        for (std::size_t k = 0; k < c; ++k)
          if (fields[k] == fields[c])
            throw TableError(source + ":" + std::to_string(number) + ": column '" + fields[c] +
                             "' appears twice in the header");
      }
      t.names_ = std::move(fields);
      t.header_line_ = number;
      continue;
    }
    if (fields.size() != t.names_.size())
      throw TableError(source + ":" + std::to_string(number) + ": " +
                       std::to_string(fields.size()) + " fields, but the header (line " +
                       std::to_string(t.header_line_) + ") has " + std::to_string(t.names_.size()) +
                       " columns");
    t.cells_.push_back(std::move(fields));
    t.lines_.push_back(number);
  }
  if (t.names_.empty()) throw TableError(source + ": no header line (empty table)");
  return t;
}

bool Table::has_column(std::string_view name) const {
  for (const auto& n : names_)
    if (n == name) return true;
  return false;
}

std::size_t Table::index_of(std::string_view column) const {
  for (std::size_t c = 0; c < names_.size(); ++c)
    if (names_[c] == column) return c;
  throw TableError(source_ + ":" + std::to_string(header_line_) + ": missing column '" +
                   std::string(column) + "' (header has: " + join(names_) + ")");
}

const std::string& Table::cell(std::size_t row, std::string_view column) const {
  return cells_.at(row)[index_of(column)];
}

std::vector<double> Table::numeric_column(std::string_view column) const {
  const std::size_t c = index_of(column);
  std::vector<double> values(cells_.size());
  for (std::size_t r = 0; r < cells_.size(); ++r) {
    const std::string& text = cells_[r][c];
    if (!parse_finite_double(text, values[r])) {
      std::ostringstream msg;
      msg << source_ << ":" << lines_[r] << ": column '" << column << "' (field " << c + 1 << "): ";
      double any = 0.0;
      const std::string_view v = text;
      const bool non_finite =
          !v.empty() &&
          std::from_chars(v.data(), v.data() + v.size(), any).ptr == v.data() + v.size();
      if (text.empty())
        msg << "empty field";
      else if (non_finite)
        msg << "'" << text << "' is not finite (NaN and infinities are not accepted)";
      else
        msg << "'" << text << "' is not a number";
      throw TableError(msg.str());
    }
  }
  return values;
}

}  // namespace densus::analysis
