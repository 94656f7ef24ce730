#include "road_profiles/road_geometry.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace wb {
namespace {

// sin(z)/z, without the cancellation of small z.
double sinc(double z) { return std::abs(z) < 1e-4 ? 1.0 - z * z / 6.0 : std::sin(z) / z; }

constexpr int kMaxNewtonIterations = 50;
constexpr double kDistanceTolerance_m = 1e-9;

}  // namespace

RoadGeometry::RoadGeometry(const Road& road) : road_(road), s_(road.grade_breakpoints_m()) {
  constant_ = s_.size() == 1;
  cos_ = std::cos(road_.grade_rad(0.0));
  sin_ = std::sin(road_.grade_rad(0.0));
  // The breakpoints' points from the first one on, then shifted so that s = 0 is the origin.
  x_.assign(s_.size(), 0.0);
  y_.assign(s_.size(), 0.0);
  for (std::size_t i = 1; i < s_.size(); ++i) {
    const RoadPoint p = along(s_[i - 1], {x_[i - 1], y_[i - 1]}, s_[i]);
    x_[i] = p.x_m;
    y_[i] = p.y_m;
  }
  const RoadPoint origin = point(0.0);
  for (std::size_t i = 0; i < s_.size(); ++i) {
    x_[i] -= origin.x_m;
    y_[i] -= origin.y_m;
  }
}

RoadPoint RoadGeometry::along(double a, const RoadPoint& at_a, double s) const {
  const double ga = road_.grade_rad(a), gs = road_.grade_rad(s), ds = s - a;
  const double mean = 0.5 * (ga + gs), half = 0.5 * (gs - ga);
  return {at_a.x_m + ds * std::cos(mean) * sinc(half), at_a.y_m + ds * std::sin(mean) * sinc(half)};
}

RoadUnder RoadGeometry::under(double x_m, double guess_m) const {
  if (constant_) return {x_m / cos_, x_m * sin_ / cos_, road_.grade_rad(0.0), cos_, sin_};
  const double s = distance_at(x_m, guess_m);
  const double grade = road_.grade_rad(s);
  return {s, point(s).y_m, grade, std::cos(grade), std::sin(grade)};
}

RoadPoint RoadGeometry::point(double s) const {
  if (constant_) return {s * cos_, s * sin_};
  // From the last breakpoint at or before s (the first, before the table starts): one piece.
  const auto after = std::upper_bound(s_.begin(), s_.end(), s);
  const std::size_t i = after == s_.begin() ? 0 : static_cast<std::size_t>(after - s_.begin()) - 1;
  return along(s_[i], {x_[i], y_[i]}, s);
}

double RoadGeometry::distance_at(double x_m, double guess_m) const {
  if (constant_) return x_m / cos_;
  // Newton on X(s) = x: X is smooth and X' = cos θ ≥ cos(atan 0.4), so it converges in a few steps.
  double s = guess_m;
  for (int i = 0; i < kMaxNewtonIterations; ++i) {
    const double step = (point(s).x_m - x_m) / std::cos(road_.grade_rad(s));
    s -= step;
    if (std::abs(step) < kDistanceTolerance_m) return s;
  }
  WB_CHECK(false, "the road distance at a horizontal position did not converge");
  return s;
}

}  // namespace wb
