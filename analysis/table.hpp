#pragma once
// A tab-separated table of named columns, as written by the engine's summaries and read by
// every fit. Format:
//   - lines whose first non-blank character is '#' are comments, blank lines are skipped;
//   - the first other line is the header: unique column names separated by tabs;
//   - every following line is one row with exactly as many tab-separated fields.
// Cells are kept as text; a column is converted to numbers only when a fit asks for it, so a
// table may carry labels (e.g. a `family` or `campaign` column) that no fit reads. Every
// error names the file, the line and the column.
#include <cstddef>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace densus::analysis {

/// A malformed or incomplete table; the message names file, line and column.
class TableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Table {
 public:
  /// Reads a TSV file; throws TableError if it cannot be opened or is malformed.
  static Table read(const std::string& path);
  /// Parses TSV text from a stream; `source` names it in error messages.
  static Table parse(std::istream& in, const std::string& source);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& column_names() const { return names_; }
  bool has_column(std::string_view name) const;
  std::size_t rows() const { return lines_.size(); }
  /// Line number (1-based, in the file) of a data row.
  std::size_t line_of_row(std::size_t row) const { return lines_.at(row); }
  /// The raw text of one cell; throws TableError on a missing column.
  const std::string& cell(std::size_t row, std::string_view column) const;
  /// A column converted to finite doubles; throws TableError on a missing column, a field
  /// that is not a number, or a NaN/infinite value.
  std::vector<double> numeric_column(std::string_view column) const;

 private:
  std::size_t index_of(std::string_view column) const;

  std::string source_;
  std::size_t header_line_ = 0;
  std::vector<std::string> names_;
  std::vector<std::vector<std::string>> cells_;  ///< cells_[row][column]
  std::vector<std::size_t> lines_;               ///< file line of each row
};

/// Writes a TSV table: each comment as a "# " line, then the header, then the rows (each with
/// as many fields as the header). Throws TableError if the file cannot be written.
void write_table(const std::string& path, const std::vector<std::string>& comments,
                 const std::vector<std::string>& header,
                 const std::vector<std::vector<std::string>>& rows);

/// Parses a whole field as a finite double ("1e-3", "+2", "-0.5"); false otherwise.
bool parse_finite_double(std::string_view text, double& value);

/// Shortest text that reads back to exactly the same double ("nan"/"inf" if non-finite).
std::string format_number(double value);

}  // namespace densus::analysis
