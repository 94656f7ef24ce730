#pragma once
/// @file
/// The straight line y = k·x + l through a set of points by ordinary least squares: the line of
/// [Ritzén 1998] ch. 4, through many points collected during an acceleration (§4.1, "estimating
/// the line can be done with LMS") or through the two points before and during a gear shift (§4.2,
/// where the fit is exact).
///
/// @system LineFit
///   input   points (x_i, y_i), any units
///   output  slope k [y/x], intercept l [y], the slope's variance from the residuals
///   state   n, the means x̄, ȳ and the centred sums S_xx = Σ(x − x̄)², S_xy = Σ(x − x̄)(y − ȳ),
///           S_yy = Σ(y − ȳ)² (updated as Welford's, so a large offset costs no precision)
///   k = S_xy/S_xx,  l = ȳ − k·x̄,  var(k) = (S_yy − k·S_xy)/((n − 2)·S_xx)  (n > 2)

#include <cstddef>

namespace wb {

/// Least-squares straight line (see file comment).
class LineFit {
 public:
  /// Adds a point; one with a non-finite coordinate is ignored.
  void add(double x, double y);
  /// Forgets every point.
  void clear() { *this = LineFit{}; }
  /// Number of points.
  std::size_t count() const { return n_; }
  /// Mean of x.
  double mean_x() const { return mean_x_; }
  /// Mean of y.
  double mean_y() const { return mean_y_; }
  /// Σ(x − x̄)², the spread the slope is learnt from.
  double sxx() const { return sxx_; }
  /// Slope k; NaN with fewer than two points or no spread in x.
  double slope() const;
  /// Intercept l = ȳ − k·x̄; NaN when the slope is.
  double intercept() const;
  /// Variance of the slope from the residuals; NaN with fewer than three points or no spread.
  double slope_variance() const;

 private:
  std::size_t n_ = 0;
  double mean_x_ = 0.0, mean_y_ = 0.0;
  double sxx_ = 0.0, sxy_ = 0.0, syy_ = 0.0;
};

}  // namespace wb
