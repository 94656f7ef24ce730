#pragma once
/// @file
/// Strict reading of TOML tables: every value is read through a TomlTable that checks
/// its type and range and remembers the key, so that finish() can reject keys nobody asked for.
/// Every error names the file, line, column and dotted key, what was found and what is accepted.

#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/error.hpp"

namespace wb {

/// Where `node` of `file` is, for messages about the dotted `key`.
SourceLocation location_of(const toml::node& node, const std::string& file, const std::string& key);

/// Parses a TOML file; a syntax error or a missing file throws InputError with its location.
/// `referenced_from` names where the path came from (empty for a command-line argument).
/// A directory is refused as such, at `referenced_from`.
toml::table parse_toml_file(const std::string& path, const SourceLocation& referenced_from = {});
/// Parses TOML text as if read from `path` (for messages and for paths relative to it).
toml::table parse_toml_text(std::string_view text, const std::string& path);

/// One table of a TOML document being read.
class TomlTable {
 public:
  /// Reads `table` of `file`; `prefix` is its dotted path ("" for the root).
  TomlTable(const toml::table& table, std::string file, std::string prefix);

  /// A required number (integer or float) in [lo, hi]; `unit` names the unit in messages.
  double number(const std::string& key, double lo, double hi, const std::string& unit);
  /// An optional number; `fallback` when absent.
  double number_or(const std::string& key, double fallback, double lo, double hi, const std::string& unit);
  /// A required number in (0, hi]: a length or period that must not be zero.
  double positive_number(const std::string& key, double hi, const std::string& unit);
  /// A required integer in [lo, hi].
  long long integer(const std::string& key, long long lo, long long hi);
  /// An optional integer.
  long long integer_or(const std::string& key, long long fallback, long long lo, long long hi);
  /// A required string.
  std::string string(const std::string& key);
  /// An optional string.
  std::string string_or(const std::string& key, const std::string& fallback);
  /// A boolean, or `fallback` if the key is absent.
  bool boolean_or(const std::string& key, bool fallback);
  /// A required array of numbers, each in [lo, hi], with at least `min_size` entries.
  std::vector<double> numbers(const std::string& key, double lo, double hi, const std::string& unit,
                              std::size_t min_size = 1);
  /// A required sub-table.
  TomlTable table(const std::string& key);
  /// An optional sub-table.
  std::optional<TomlTable> table_if(const std::string& key);
  /// An optional array of tables ([[key]]); empty when absent.
  std::vector<TomlTable> tables(const std::string& key);
  /// True when the key is present; the key counts as accepted here.
  bool has(const std::string& key);
  /// True when the key is present and holds a string (for a key that takes a number or a word).
  bool holds_string(const std::string& key) const;
  /// Throws InputError for the first key present but never looked up, listing the accepted keys.
  void finish() const;
  /// The keys present, in the table's order, none of them counted as accepted.
  std::vector<std::string> keys() const;
  /// The node at a present key, whatever it holds, counted as accepted; nullptr when absent. For
  /// a caller that reads a free-form table itself (a study's factors).
  const toml::node* node(const std::string& key);

  /// Location of a key (or of the table itself for an empty key).
  SourceLocation where(const std::string& key) const;
  /// The file being read.
  const std::string& file() const { return file_; }
  /// The dotted path of a key in this table.
  std::string path_of(const std::string& key) const;

 private:
  const toml::node& require(const std::string& key);
  const toml::node* lookup(const std::string& key);
  double as_number(const toml::node& node, const std::string& key, double lo, double hi, const std::string& unit,
                   bool lo_open = false) const;

  const toml::table* table_;
  std::string file_;
  std::string prefix_;
  std::vector<std::string> asked_;  // every key looked up, present or not
};

}  // namespace wb
