#pragma once
/// @file
/// The accepted range of an option, and the one check every options struct of can/ uses in its
/// validate(): "bus.ccvs1.period_s = -1 is outside (0, 10]". core/parameter_check.hpp's
/// check_range() knows closed ranges only; a period or a phase needs an open end.

#include <string>
#include <string_view>

namespace wb {

/// A range of real numbers whose ends are open or closed.
struct Interval {
  double lo = 0.0;       ///< lower end
  double hi = 0.0;       ///< upper end
  bool lo_open = false;  ///< true: lo itself is outside
  bool hi_open = false;  ///< true: hi itself is outside

  /// [lo, hi].
  static Interval closed(double lo, double hi) { return {lo, hi, false, false}; }
  /// (lo, hi].
  static Interval open_closed(double lo, double hi) { return {lo, hi, true, false}; }
  /// [lo, hi).
  static Interval closed_open(double lo, double hi) { return {lo, hi, false, true}; }

  /// True when x is inside (NaN never is).
  bool contains(double x) const;
  /// The range as a mathematician writes it, e.g. "(0, 10]".
  std::string str() const;
};

/// Throws InputError "key = value is outside range" unless range contains value.
void require_in(std::string_view key, double value, const Interval& range);

}  // namespace wb
