#include "core/parameter_check.hpp"

#include <charconv>
#include <cmath>

#include "core/error.hpp"

namespace wb {

std::string format_number(double value) {
  // std::to_chars without a precision writes the shortest decimal that reads back to the same
  // double (0.1, not 0.10000000000000001), the same text on every standard library. Like Python's
  // repr, plain notation from 1e-4 to 1e16 (200000, not 2e+05), an exponent outside.
  const double magnitude = std::abs(value);
  const bool plain = magnitude == 0.0 || (magnitude >= 1e-4 && magnitude < 1e16) || !std::isfinite(value);
  char buffer[400];  // a fixed-notation double has at most ~330 characters; plain ones here far fewer
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value,
                                    plain ? std::chars_format::fixed : std::chars_format::scientific);
  return std::string(buffer, result.ptr);
}

bool Interval::contains(double x) const {
  const bool above_lo = lo_open ? x > lo : x >= lo;
  const bool below_hi = hi_open ? x < hi : x <= hi;
  return above_lo && below_hi;
}

std::string Interval::str() const {
  return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + (hi_open ? ")" : "]");
}

void require_in(const std::string& name, double value, const Interval& range) {
  if (!range.contains(value)) throw InputError(name + " = " + format_number(value) + " is outside " + range.str());
}

void check_range(const std::string& name, double value, double lo, double hi) {
  if (!std::isfinite(value)) {
    throw InputError(name + " = " + format_number(value) + " is not finite; expected a number in " +
                     Interval::closed(lo, hi).str());
  }
  require_in(name, value, Interval::closed(lo, hi));
}

void check_values(const std::string& name, const std::vector<double>& values, double lo, double hi) {
  for (std::size_t i = 0; i < values.size(); ++i) check_range(name + "[" + std::to_string(i) + "]", values[i], lo, hi);
}

void check_size(const std::string& name, std::size_t size, std::size_t expected) {
  if (size != expected) {
    throw InputError(name + " has " + std::to_string(size) + " entries; expected " + std::to_string(expected));
  }
}

void check_table(const std::string& name, const std::vector<double>& x, std::size_t expected, double min) {
  if (x.empty()) throw InputError(name + " is empty; expected at least one breakpoint");
  check_size(name, x.size(), expected);
  for (std::size_t i = 0; i < x.size(); ++i) {
    check_range(name + "[" + std::to_string(i) + "]", x[i], min, 1e12);
    if (i > 0 && !(x[i] > x[i - 1])) {
      throw InputError(name + "[" + std::to_string(i) + "] = " + format_number(x[i]) +
                       " does not increase; breakpoints must increase strictly");
    }
  }
}

}  // namespace wb
