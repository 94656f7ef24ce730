#include "estimators/line_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wb {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void LineFit::add(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  ++n_;
  const double n = static_cast<double>(n_);
  const double dx = x - mean_x_;
  const double dy = y - mean_y_;
  mean_x_ += dx / n;
  mean_y_ += dy / n;
  // Welford: (x − x̄_old)·(y − ȳ_new) accumulates the centred cross product exactly.
  sxx_ += dx * (x - mean_x_);
  sxy_ += dx * (y - mean_y_);
  syy_ += dy * (y - mean_y_);
}

double LineFit::slope() const {
  if (n_ < 2 || !(sxx_ > 0.0)) return kNaN;
  return sxy_ / sxx_;
}

double LineFit::intercept() const {
  const double k = slope();
  return std::isnan(k) ? kNaN : mean_y_ - k * mean_x_;
}

double LineFit::slope_variance() const {
  if (n_ < 3 || !(sxx_ > 0.0)) return kNaN;
  const double k = sxy_ / sxx_;
  const double residual = std::max(0.0, syy_ - k * sxy_);
  return residual / (static_cast<double>(n_ - 2) * sxx_);
}

}  // namespace wb
