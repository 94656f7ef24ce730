#pragma once
/// @file
/// The road as functions of distance along it. This first form carries grade only; surface,
/// curvature, position and wind are added beside it as later models need them.
///
/// Grade θ is the road angle, positive uphill [rad]; a file gives it in percent (100·tan θ).

#include <vector>

#include "core/linear_table.hpp"

namespace wb {

/// A road: grade against distance, piecewise linear between breakpoints, constant past the ends.
class Road {
 public:
  /// A road of constant grade.
  static Road constant_grade(double grade_rad);
  /// A road whose grade is given at increasing distances [m] (linear in between).
  static Road grade_table(std::vector<double> distance_m, std::vector<double> grade_rad);

  /// Grade at distance s [rad], positive uphill.
  double grade_rad(double distance_m) const { return grade_(distance_m); }

 private:
  explicit Road(LinearTable grade) : grade_(std::move(grade)) {}
  LinearTable grade_;
};

/// Grade angle [rad] of a grade in percent (rise over run × 100).
double grade_pct_to_rad(double grade_pct);
/// Grade in percent of a grade angle [rad].
double grade_rad_to_pct(double grade_rad);

}  // namespace wb
