#include "scenarios/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/parameter_check.hpp"
#include "core/text_excerpt.hpp"

namespace wb {

SourceLocation location_of(const toml::node& node, const std::string& file, const std::string& key) {
  const toml::source_region& src = node.source();
  return SourceLocation{file, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column), key};
}

namespace {

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date or time";
  }
}

std::string range_text(double lo, double hi, const std::string& unit) {
  return "[" + format_number(lo) + ", " + format_number(hi) + "]" + (unit.empty() ? "" : " " + unit);
}

}  // namespace

toml::table parse_toml_file(const std::string& path, const SourceLocation& referenced_from) {
  const auto fail = [&](const std::string& what, const std::string& hint) -> toml::table {
    if (referenced_from.file.empty()) throw InputError(what);
    throw InputError(referenced_from, what + hint);
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return fail("'" + path + "' is a directory; expected a TOML file", "");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("cannot open '" + path + "'", " (paths are relative to the file that names them)");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_toml_text(text.str(), path);
}

toml::table parse_toml_text(std::string_view text, const std::string& path) {
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& begin = e.source().begin;
    // toml++ quotes the offending text: escape it, a binary file must not reach the terminal raw.
    throw InputError(SourceLocation{path, static_cast<int>(begin.line), static_cast<int>(begin.column), ""},
                     "TOML syntax error: " + printable_text(e.description()));
  }
}

TomlTable::TomlTable(const toml::table& table, std::string file, std::string prefix)
    : table_(&table), file_(std::move(file)), prefix_(std::move(prefix)) {}

std::string TomlTable::path_of(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

SourceLocation TomlTable::where(const std::string& key) const {
  if (!key.empty()) {
    if (const toml::node* node = table_->get(key)) return location_of(*node, file_, path_of(key));
  }
  return location_of(*table_, file_, key.empty() ? prefix_ : path_of(key));
}

bool TomlTable::holds_string(const std::string& key) const {
  const toml::node* node = table_->get(key);
  return node != nullptr && node->is_string();
}

bool TomlTable::has(const std::string& key) { return lookup(key) != nullptr; }

std::vector<std::string> TomlTable::keys() const {
  std::vector<std::string> keys;
  for (const auto& [key, node] : *table_) keys.emplace_back(key.str());
  return keys;
}

const toml::node* TomlTable::node(const std::string& key) { return lookup(key); }


const toml::node* TomlTable::lookup(const std::string& key) {
  if (std::find(asked_.begin(), asked_.end(), key) == asked_.end()) asked_.push_back(key);
  return table_->get(key);
}

const toml::node& TomlTable::require(const std::string& key) {
  const toml::node* node = lookup(key);
  if (!node) throw InputError(where(""), "missing key '" + path_of(key) + "'");
  return *node;
}

double TomlTable::as_number(const toml::node& node, const std::string& key, double lo, double hi,
                            const std::string& unit, bool lo_open) const {
  std::optional<double> value;
  if (const auto* f = node.as_floating_point()) value = f->get();
  if (const auto* i = node.as_integer()) value = static_cast<double>(i->get());
  const SourceLocation at = location_of(node, file_, path_of(key));
  const std::string range = lo_open ? "(" + range_text(lo, hi, unit).substr(1) : range_text(lo, hi, unit);
  if (!value) throw InputError(at, "expected a number in " + range + ", found " + type_name(node));
  if (!(std::isfinite(*value) && (lo_open ? *value > lo : *value >= lo) && *value <= hi)) {
    throw InputError(at, format_number(*value) + " is outside " + range);
  }
  return *value;
}

double TomlTable::positive_number(const std::string& key, double hi, const std::string& unit) {
  return as_number(require(key), key, 0.0, hi, unit, /* lo_open = */ true);
}

double TomlTable::number(const std::string& key, double lo, double hi, const std::string& unit) {
  return as_number(require(key), key, lo, hi, unit);
}

double TomlTable::number_or(const std::string& key, double fallback, double lo, double hi, const std::string& unit) {
  const toml::node* node = lookup(key);
  return node ? as_number(*node, key, lo, hi, unit) : fallback;
}

long long TomlTable::integer(const std::string& key, long long lo, long long hi) {
  const toml::node& node = require(key);
  const SourceLocation at = location_of(node, file_, path_of(key));
  const auto* i = node.as_integer();
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!i) throw InputError(at, "expected an integer in " + range + ", found " + type_name(node));
  if (i->get() < lo || i->get() > hi) throw InputError(at, std::to_string(i->get()) + " is outside " + range);
  return i->get();
}

long long TomlTable::integer_or(const std::string& key, long long fallback, long long lo, long long hi) {
  return lookup(key) ? integer(key, lo, hi) : fallback;
}

std::string TomlTable::string(const std::string& key) {
  const toml::node& node = require(key);
  const auto* s = node.as_string();
  if (!s) throw InputError(location_of(node, file_, path_of(key)), "expected a string, found " + type_name(node));
  return s->get();
}

std::string TomlTable::string_or(const std::string& key, const std::string& fallback) {
  return lookup(key) ? string(key) : fallback;
}

bool TomlTable::boolean_or(const std::string& key, bool fallback) {
  const toml::node* node = lookup(key);
  if (!node) return fallback;
  const auto* b = node->as_boolean();
  if (!b) throw InputError(location_of(*node, file_, path_of(key)), "expected true or false, found " + type_name(*node));
  return b->get();
}

std::vector<double> TomlTable::numbers(const std::string& key, double lo, double hi, const std::string& unit,
                                       std::size_t min_size) {
  const toml::node& node = require(key);
  const auto* array = node.as_array();
  const SourceLocation at = location_of(node, file_, path_of(key));
  if (!array) throw InputError(at, "expected an array of numbers in " + range_text(lo, hi, unit) + ", found " + type_name(node));
  if (array->size() < min_size) {
    throw InputError(at, "expected at least " + std::to_string(min_size) + " numbers, found " + std::to_string(array->size()));
  }
  std::vector<double> out;
  out.reserve(array->size());
  for (std::size_t i = 0; i < array->size(); ++i) {
    out.push_back(as_number(*array->get(i), key + "[" + std::to_string(i) + "]", lo, hi, unit));
  }
  return out;
}

TomlTable TomlTable::table(const std::string& key) {
  const toml::node& node = require(key);
  const auto* t = node.as_table();
  if (!t) throw InputError(location_of(node, file_, path_of(key)), "expected a table, found " + type_name(node));
  return TomlTable(*t, file_, path_of(key));
}

std::optional<TomlTable> TomlTable::table_if(const std::string& key) {
  if (!lookup(key)) return std::nullopt;
  return table(key);
}

std::vector<TomlTable> TomlTable::tables(const std::string& key) {
  std::vector<TomlTable> out;
  const toml::node* node = lookup(key);
  if (!node) return out;
  const auto* array = node->as_array();
  if (!array || !array->is_array_of_tables()) {
    throw InputError(location_of(*node, file_, path_of(key)),
                     "expected an array of tables ([[" + path_of(key) + "]]), found " + type_name(*node));
  }
  for (std::size_t i = 0; i < array->size(); ++i) {
    out.emplace_back(*array->get(i)->as_table(), file_, path_of(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

void TomlTable::finish() const {
  for (const auto& [key, node] : *table_) {
    (void)node;
    const std::string name(key.str());
    if (std::find(asked_.begin(), asked_.end(), name) != asked_.end()) continue;
    std::string accepted;
    for (const auto& k : asked_) accepted += (accepted.empty() ? "" : ", ") + k;
    const toml::source_region& src = key.source();  // point at the key, not its value
    throw InputError(SourceLocation{file_, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column), path_of(name)},
                     "unknown key" + (accepted.empty() ? std::string(" (this table takes none)") : "; accepted keys: " + accepted));
  }
}

}  // namespace wb
