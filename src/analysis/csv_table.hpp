#pragma once
/// A results table read from CSV: a header row, then data rows; '#' lines and blank lines are
/// comments. Cells are kept as text; numeric columns are converted on request, and every bad
/// cell is an InputError naming the file, line and column.
#include <string>
#include <vector>

namespace ft4dem::analysis {

class CsvTable {
 public:
  /// Reads `path`; throws InputError if it cannot be opened or is malformed.
  static CsvTable read(const std::string& path);
  /// Parses `text`; `source` names it in messages (a file name).
  static CsvTable parse(const std::string& text, const std::string& source);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t rows() const { return cells_.size(); }
  bool has(const std::string& column) const;
  /// Index of `column`; throws InputError listing the columns that exist. `hint` ends the message.
  std::size_t column(const std::string& column, const std::string& hint = "") const;
  const std::string& cell(std::size_t row, std::size_t col) const { return cells_[row][col]; }
  /// Line number in the file of data row `row` (0-based row).
  long line(std::size_t row) const { return lines_[row]; }
  /// The numeric value of one cell: finite number or InputError "file:line: column 'c': ...".
  double number(std::size_t row, std::size_t col) const;

 private:
  std::string source_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> cells_;
  std::vector<long> lines_;
};

/// Parses a whole string as a finite double (leading/trailing blanks allowed); false otherwise.
bool parse_double(const std::string& text, double& value);

}  // namespace ft4dem::analysis
