#pragma once
/// Strict reading of TOML configuration: every key read is checked for type and range, and
/// finish() rejects every key that was not read, naming the file, line and key.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/error.hpp"
#include "core/vec3.hpp"

namespace ft4dem::io {

/// Parses a TOML file; a syntax error becomes an InputError with file and line.
toml::table parse_toml_file(const std::string& path);

/// A view of one TOML table that records which keys were read.
class ConfigTable {
 public:
  /// `file` for messages; `path` is the dotted name of this table ("" for the root).
  ConfigTable(const toml::table& table, std::string file, std::string path);

  bool has(const std::string& key) const;

  double get_double(const std::string& key);
  double get_double(const std::string& key, double fallback);
  std::optional<double> get_optional_double(const std::string& key);
  long get_int(const std::string& key);
  long get_int(const std::string& key, long fallback);
  bool get_bool(const std::string& key, bool fallback);
  std::string get_string(const std::string& key);
  std::string get_string(const std::string& key, const std::string& fallback);
  /// A string that must be one of `allowed`.
  std::string get_choice(const std::string& key, const std::vector<std::string>& allowed,
                         const std::string& fallback);
  Vec3 get_vec3(const std::string& key);
  Vec3 get_vec3(const std::string& key, const Vec3& fallback);
  std::vector<double> get_doubles(const std::string& key);
  std::vector<std::string> get_strings(const std::string& key);

  ConfigTable table(const std::string& key);
  std::optional<ConfigTable> optional_table(const std::string& key);
  /// An array of tables ([[key]]); empty when absent.
  std::vector<ConfigTable> tables(const std::string& key);
  /// The keys of this table, in file order (for [materials.NAME] style tables).
  std::vector<std::string> keys() const;

  /// Checks a value already read; throws InputError naming the key when `ok` is false.
  void require(bool ok, const std::string& key, const std::string& what_is_allowed) const;

  /// Throws InputError for the first key of this table that was never read.
  void finish() const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  /// "file:line: path.key" for a key of this table.
  std::string where(const std::string& key) const;

 private:
  const toml::node* node(const std::string& key);
  const toml::node& required(const std::string& key);
  [[noreturn]] void type_error(const std::string& key, const std::string& expected) const;

  const toml::table* table_;
  std::string file_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> used_;
};

}  // namespace ft4dem::io
