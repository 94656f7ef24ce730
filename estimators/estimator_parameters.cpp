#include "estimators/estimator_parameters.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/parameter_check.hpp"

namespace wb {
namespace {

std::string range(double min, double max) { return "[" + format_number(min) + ", " + format_number(max) + "]"; }

// Why `x` is not a number within the spec's range, or "".
std::string check_number(const ParameterSpec& spec, double x, const std::string& what) {
  if (!(x >= spec.min && x <= spec.max)) {
    return what + " = " + format_number(x) + " is outside " + range(spec.min, spec.max);
  }
  if (spec.kind == ParameterKind::kInteger && x != std::floor(x)) {
    return what + " = " + format_number(x) + " must be a whole number in " + range(spec.min, spec.max);
  }
  return "";
}

const char* kind_name(ParameterKind kind) {
  switch (kind) {
    case ParameterKind::kNumber: return "a number";
    case ParameterKind::kInteger: return "a whole number";
    case ParameterKind::kNumbers: return "an array of numbers";
    case ParameterKind::kPath: return "a file path";
  }
  return "?";
}

}  // namespace

ParameterSpec ParameterSpec::number(std::string key, double default_value, double min, double max, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.kind = ParameterKind::kNumber;
  s.default_value = default_value;
  s.min = min;
  s.max = max;
  s.doc = std::move(doc);
  return s;
}

ParameterSpec ParameterSpec::integer(std::string key, long long default_value, long long min, long long max, std::string doc) {
  ParameterSpec s = number(std::move(key), static_cast<double>(default_value), static_cast<double>(min),
                           static_cast<double>(max), std::move(doc));
  s.kind = ParameterKind::kInteger;
  return s;
}

ParameterSpec ParameterSpec::numbers(std::string key, std::vector<double> default_value, double min, double max,
                                     std::size_t min_count, std::size_t max_count, std::string doc) {
  ParameterSpec s = number(std::move(key), 0.0, min, max, std::move(doc));
  s.kind = ParameterKind::kNumbers;
  s.default_value = std::move(default_value);
  s.min_count = min_count;
  s.max_count = max_count;
  return s;
}

ParameterSpec ParameterSpec::path(std::string key, std::string default_value, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.kind = ParameterKind::kPath;
  s.default_value = std::move(default_value);
  s.doc = std::move(doc);
  return s;
}

std::string ParameterSpec::check(const ParameterValue& value) const {
  switch (kind) {
    case ParameterKind::kNumber:
    case ParameterKind::kInteger:
      if (const double* x = std::get_if<double>(&value)) return check_number(*this, *x, key);
      break;
    case ParameterKind::kNumbers:
      if (const auto* xs = std::get_if<std::vector<double>>(&value)) {
        if (xs->size() < min_count || xs->size() > max_count) {
          return key + " holds " + std::to_string(xs->size()) + " numbers; expected " + std::to_string(min_count) +
                 (min_count == max_count ? "" : " to " + std::to_string(max_count));
        }
        for (std::size_t i = 0; i < xs->size(); ++i) {
          const std::string why = check_number(*this, (*xs)[i], key + "[" + std::to_string(i) + "]");
          if (!why.empty()) return why;
        }
        return "";
      }
      break;
    case ParameterKind::kPath:
      if (std::holds_alternative<std::string>(value)) return "";
      break;
  }
  return key + " must be " + kind_name(kind);
}

EstimatorParameters EstimatorParameters::defaults(const std::vector<ParameterSpec>& specs) {
  EstimatorParameters p;
  for (const ParameterSpec& s : specs) p.set(s.key, s.default_value);
  return p;
}

const ParameterValue& EstimatorParameters::at(const std::string& key) const {
  const auto it = values_.find(key);
  WB_CHECK(it != values_.end(), "no estimator parameter '" + key + "'");
  return it->second;
}

double EstimatorParameters::number(const std::string& key) const {
  const double* x = std::get_if<double>(&at(key));
  WB_CHECK(x != nullptr, "estimator parameter '" + key + "' is not a number");
  return *x;
}

long long EstimatorParameters::integer(const std::string& key) const {
  const double x = number(key);
  WB_CHECK(x == std::floor(x) && std::abs(x) < 9.0e15, "estimator parameter '" + key + "' is not a whole number");
  return static_cast<long long>(x);
}

const std::vector<double>& EstimatorParameters::numbers(const std::string& key) const {
  const auto* xs = std::get_if<std::vector<double>>(&at(key));
  WB_CHECK(xs != nullptr, "estimator parameter '" + key + "' is not an array of numbers");
  return *xs;
}

const std::string& EstimatorParameters::path(const std::string& key) const {
  const auto* p = std::get_if<std::string>(&at(key));
  WB_CHECK(p != nullptr, "estimator parameter '" + key + "' is not a path");
  return *p;
}

}  // namespace wb
