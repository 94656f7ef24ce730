#pragma once
/// @file
/// A piecewise-linear function y(x) given by breakpoints, held constant beyond the ends. One type
/// serves road grade against distance, engine torque against speed and a cycle's speed against time.

#include <cstddef>
#include <vector>

namespace wb {

/// y(x) through (x_i, y_i), linear between breakpoints, flat outside [x_0, x_n-1].
class LinearTable {
 public:
  /// Requires at least one point, x strictly increasing and finite values; throws InternalError
  /// otherwise (loaders validate user tables before they get here).
  LinearTable(std::vector<double> x, std::vector<double> y);

  /// y at x, NaN for a NaN x (binary search: no cached state, so one table may be shared between threads).
  double operator()(double x) const;
  /// The breakpoints' abscissae.
  const std::vector<double>& x() const { return x_; }
  /// The breakpoints' ordinates.
  const std::vector<double>& y() const { return y_; }

 private:
  std::vector<double> x_;
  std::vector<double> y_;
};

}  // namespace wb
