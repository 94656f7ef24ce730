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

  /// Where x falls: the segment and the weight within it, so tables on the same breakpoints can
  /// share one search (see at()).
  struct Position {
    std::size_t index = 0;  ///< first breakpoint of the segment
    double weight = 0.0;    ///< 0 at x[index], 1 at x[index + 1] (clamped to the ends)
  };
  /// y at x, NaN for a NaN x (no cached state, so one table may be shared between threads; breakpoints
  /// at equal spacing, as a 1 Hz cycle's or a resampled curve's, are found by arithmetic, others by
  /// binary search).
  double operator()(double x) const;
  /// The position of x (x must not be NaN).
  Position locate(double x) const;
  /// y at a position located in a table with the same breakpoints.
  double at(const Position& p) const {
    return p.index + 1 < y_.size() ? y_[p.index] + p.weight * (y_[p.index + 1] - y_[p.index]) : y_[p.index];
  }
  /// The breakpoints' abscissae.
  const std::vector<double>& x() const { return x_; }
  /// The breakpoints' ordinates.
  const std::vector<double>& y() const { return y_; }

 private:
  std::vector<double> x_;
  std::vector<double> y_;
  double uniform_step_ = 0.0;  // the spacing when every segment has the same length, else 0
};

}  // namespace wb
