#include "can/interval.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/parameter_check.hpp"

namespace wb {

bool Interval::contains(double x) const {
  const bool above_lo = lo_open ? x > lo : x >= lo;
  const bool below_hi = hi_open ? x < hi : x <= hi;
  return above_lo && below_hi;
}

std::string Interval::str() const {
  return fmt::format("{}{}, {}{}", lo_open ? '(' : '[', format_number(lo), format_number(hi),
                     hi_open ? ')' : ']');
}

void require_in(std::string_view key, double value, const Interval& range) {
  if (!range.contains(value)) {
    throw InputError(fmt::format("{} = {} is outside {}", key, format_number(value), range.str()));
  }
}

}  // namespace wb
