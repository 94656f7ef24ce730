#pragma once
/// @file
/// An estimator's parameters, set by name: numbers, integers, arrays of numbers and file paths. A
/// ParameterSpec says what a key holds (kind, range, default, meaning); EstimatorParameters holds
/// the values of one estimator instance, every key of its type filled in. Scenario and study files
/// set them by the same names, so a tuner reaches every one.

#include <cstddef>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace wb {

/// What a parameter holds.
enum class ParameterKind {
  kNumber,   ///< one real number within [min, max]
  kInteger,  ///< one whole number within [min, max]
  kNumbers,  ///< an array of real numbers, each within [min, max], min_count..max_count of them
  kPath,     ///< a file path; relative paths are resolved against the file that gave them
};

/// The value of one parameter: a number (kNumber, kInteger), an array (kNumbers) or a path (kPath).
using ParameterValue = std::variant<double, std::vector<double>, std::string>;

/// One parameter of an estimator type.
struct ParameterSpec {
  std::string key;          ///< name in a scenario file, with its unit suffix (e.g. "min_speed_kmh")
  ParameterKind kind = ParameterKind::kNumber;
  ParameterValue default_value;  ///< value when the file does not give one (a path may default to "": none)
  double min = 0.0;         ///< smallest accepted number, or array element (inclusive)
  double max = 0.0;         ///< largest accepted number, or array element (inclusive)
  std::size_t min_count = 0;  ///< kNumbers: fewest elements
  std::size_t max_count = 0;  ///< kNumbers: most elements
  std::string doc;          ///< one line: what it does, with its unit

  /// A real number in [min, max].
  static ParameterSpec number(std::string key, double default_value, double min, double max, std::string doc);
  /// A whole number in [min, max].
  static ParameterSpec integer(std::string key, long long default_value, long long min, long long max, std::string doc);
  /// An array of min_count..max_count numbers, each in [min, max].
  static ParameterSpec numbers(std::string key, std::vector<double> default_value, double min, double max,
                               std::size_t min_count, std::size_t max_count, std::string doc);
  /// A file path; `default_value` "" means none given.
  static ParameterSpec path(std::string key, std::string default_value, std::string doc);

  /// Why `value` does not fit this spec ("" if it does): wrong kind, out of range, wrong count,
  /// a fraction for an integer. Names the key and the expected range.
  std::string check(const ParameterValue& value) const;
};

/// The parameter values of one estimator instance, by key.
class EstimatorParameters {
 public:
  /// Every key of `specs` at its default.
  static EstimatorParameters defaults(const std::vector<ParameterSpec>& specs);

  /// Sets `key` (no check here; make_estimator checks every value against its spec).
  void set(const std::string& key, ParameterValue value) { values_[key] = std::move(value); }
  /// True if `key` holds a value.
  bool contains(const std::string& key) const { return values_.count(key) != 0; }

  /// The number `key` holds (kNumber); InternalError if it holds none.
  double number(const std::string& key) const;
  /// The whole number `key` holds (kInteger).
  long long integer(const std::string& key) const;
  /// The array `key` holds (kNumbers).
  const std::vector<double>& numbers(const std::string& key) const;
  /// The path `key` holds (kPath); "" for none.
  const std::string& path(const std::string& key) const;

  /// Every value, by key (in key order).
  const std::map<std::string, ParameterValue>& values() const { return values_; }

 private:
  const ParameterValue& at(const std::string& key) const;
  std::map<std::string, ParameterValue> values_;
};

}  // namespace wb
