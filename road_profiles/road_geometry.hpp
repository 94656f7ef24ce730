#pragma once
/// @file
/// The road as a curve in the vertical plane, for a plant that places wheels on it: the point at
/// distance s along the road, and the distance whose point lies at a given horizontal position.
///
/// @system RoadGeometry
/// X(s) = ∫₀ˢ cos θ(u) du,  Y(s) = ∫₀ˢ sin θ(u) du  (the road's grade θ(s), linear between its
/// breakpoints and constant past the ends, so each piece integrates in closed form:
///   X(s) − X(a) = Δs·cos θ̄·sinc(k·Δs/2),  Y(s) − Y(a) = Δs·sin θ̄·sinc(k·Δs/2),
///   θ̄ = (θ(a) + θ(s))/2, k = dθ/ds on the piece). The origin is the road at s = 0.

#include <vector>

#include "road_profiles/road.hpp"

namespace wb {

/// A point of the road in the vertical plane [m], X forward and level, Y up.
struct RoadPoint {
  double x_m = 0.0;
  double y_m = 0.0;
};

/// The road under a horizontal position: its distance, height and slope there.
struct RoadUnder {
  double distance_m = 0.0;  ///< s
  double height_m = 0.0;    ///< Y(s)
  double grade_rad = 0.0;   ///< θ(s)
  double cos_grade = 1.0, sin_grade = 0.0;
};

/// The road's curve (see the file comment).
class RoadGeometry {
 public:
  /// The curve of `road` (a copy: roads are small).
  explicit RoadGeometry(const Road& road);
  /// The point at distance s along the road (any s, before the start too).
  RoadPoint point(double distance_m) const;
  /// The distance along the road whose point lies at horizontal position x; `guess` starts the
  /// search (the last answer, usually).
  double distance_at(double x_m, double guess_m) const;
  /// The road under horizontal position x (its distance, height and slope); `guess` as above.
  RoadUnder under(double x_m, double guess_m) const;
  /// The road.
  const Road& road() const { return road_; }

 private:
  // The point at s from the point of a, with a and s on one piece of the grade table.
  RoadPoint along(double a, const RoadPoint& at_a, double s) const;

  Road road_;
  std::vector<double> s_, x_, y_;  // the breakpoints and their points
  bool constant_ = false;          // one grade all along: everything in closed form
  double cos_ = 1.0, sin_ = 0.0;
};

}  // namespace wb
