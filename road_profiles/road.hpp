#pragma once
/// @file
/// The road as functions of distance along it: grade and surface. Curvature, position and wind
/// are added beside them as later models need them.
///
/// Grade θ is the road angle, positive uphill [rad]; a file gives it in percent (100·tan θ).

#include <vector>

#include "core/linear_table.hpp"
#include "road_profiles/surface.hpp"

namespace wb {

/// A road: grade against distance, piecewise linear between breakpoints, constant past the ends;
/// one surface all along (asphalt unless it says otherwise).
class Road {
 public:
  /// A road of constant grade.
  static Road constant_grade(double grade_rad, Surface surface = known_surfaces().front());
  /// A road whose grade is given at increasing distances [m] (linear in between).
  static Road grade_table(std::vector<double> distance_m, std::vector<double> grade_rad,
                          Surface surface = known_surfaces().front());

  /// Grade at distance s [rad], positive uphill.
  double grade_rad(double distance_m) const { return grade_(distance_m); }
  /// The distances of the grade table's breakpoints [m] (one for a constant grade).
  const std::vector<double>& grade_breakpoints_m() const { return grade_.x(); }
  /// The surface at distance s.
  const Surface& surface(double /*distance_m*/) const { return surface_; }

 private:
  Road(LinearTable grade, Surface surface) : grade_(std::move(grade)), surface_(std::move(surface)) {}
  LinearTable grade_;
  Surface surface_;
};

/// Grade angle [rad] of a grade in percent (rise over run × 100).
double grade_pct_to_rad(double grade_pct);
/// Grade in percent of a grade angle [rad].
double grade_rad_to_pct(double grade_rad);

}  // namespace wb
