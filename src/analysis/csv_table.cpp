#include "analysis/csv_table.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace ft4dem::analysis {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// Splits one CSV line; double-quoted fields may hold commas and "" for a quote.
std::vector<std::string> split_line(const std::string& line, const std::string& where_) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  bool was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          field.push_back('"');
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field.push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
      was_quoted = true;
    } else if (c == ',') {
      out.push_back(was_quoted ? field : trim(field));
      field.clear();
      was_quoted = false;
    } else {
      field.push_back(c);
    }
  }
  if (quoted) throw InputError(where_ + ": unterminated quoted field");
  out.push_back(was_quoted ? field : trim(field));
  return out;
}

}  // namespace

bool parse_double(const std::string& text, double& value) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  const char* first = t.data();
  if (*first == '+') ++first;
  const char* last = t.data() + t.size();
  const auto r = std::from_chars(first, last, value);
  return r.ec == std::errc() && r.ptr == last && std::isfinite(value);
}

CsvTable CsvTable::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the results table");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

CsvTable CsvTable::parse(const std::string& text, const std::string& source) {
  CsvTable t;
  t.source_ = source;
  std::istringstream in(text);
  std::string raw;
  long line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    auto fields = split_line(line, where(source, line_no, ""));
    if (t.header_.empty()) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i].empty())
          throw InputError(where(source, line_no, "") + ": header column " +
                           std::to_string(i + 1) + " has no name");
        for (std::size_t j = 0; j < i; ++j)
          if (fields[j] == fields[i])
            throw InputError(where(source, line_no, "") + ": header names column '" + fields[i] +
                             "' twice");
      }
      t.header_ = std::move(fields);
      continue;
    }
    if (fields.size() != t.header_.size())
      throw InputError(where(source, line_no, "") + ": " + std::to_string(fields.size()) +
                       " fields, but the header has " + std::to_string(t.header_.size()));
    t.cells_.push_back(std::move(fields));
    t.lines_.push_back(line_no);
  }
  if (t.header_.empty()) throw InputError(source + ": empty table (no header row)");
  return t;
}

bool CsvTable::has(const std::string& column) const {
  for (const auto& h : header_)
    if (h == column) return true;
  return false;
}

std::size_t CsvTable::column(const std::string& column, const std::string& hint) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == column) return i;
  std::string cols;
  for (const auto& h : header_) cols += (cols.empty() ? "" : ", ") + h;
  throw InputError(source_ + ": no column '" + column + "' (columns are: " + cols + ")" +
                   (hint.empty() ? "" : "; " + hint));
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& c = cells_[row][col];
  double v = 0;
  if (parse_double(c, v)) return v;
  const std::string w = where(source_, lines_[row], "column '" + header_[col] + "'");
  if (c.empty()) throw InputError(w + ": missing value");
  const std::string lower = [&] {
    std::string s;
    for (char ch : c) s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
    return s;
  }();
  if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
    throw InputError(w + ": '" + c + "' is not a finite number");
  throw InputError(w + ": '" + c + "' is not a number");
}

}  // namespace ft4dem::analysis
