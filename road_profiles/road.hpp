#pragma once
/// @file
/// The road as functions of distance along it: grade and surface, and its place on the earth (the
/// latitude and longitude of its start and its heading; road_profiles/road_track.hpp). Curvature
/// and wind are added beside them as later models need them.
///
/// Grade θ is the road angle, positive uphill [rad]; a file gives it in percent (100·tan θ).

#include <vector>

#include "core/linear_table.hpp"
#include "road_profiles/surface.hpp"

namespace wb {

/// Where a road lies on the earth: its start and the heading it runs along (straight: no
/// curvature yet). Degrees, as a map gives them. The default is Munich, Marienplatz (48.137° N,
/// 11.575° E), heading east.
struct RoadPlace {
  double start_latitude_deg = 48.137;   ///< latitude of the road at s = 0 [deg], north positive, [−85, 85]
  double start_longitude_deg = 11.575;  ///< longitude of the road at s = 0 [deg], east positive, [−180, 180]
  double heading_deg = 90.0;            ///< the road's direction, clockwise from true north [deg], [0, 360)
  /// Throws InputError naming the field, its value and its range when one is out of its range or NaN.
  void validate() const;
};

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
  /// Where it lies on the earth.
  const RoadPlace& place() const { return place_; }
  /// The same road placed at `place` (validated).
  Road with_place(const RoadPlace& place) const;

 private:
  Road(LinearTable grade, Surface surface) : grade_(std::move(grade)), surface_(std::move(surface)) {}
  LinearTable grade_;
  Surface surface_;
  RoadPlace place_;
};

/// Grade angle [rad] of a grade in percent (rise over run × 100).
double grade_pct_to_rad(double grade_pct);
/// Grade in percent of a grade angle [rad].
double grade_rad_to_pct(double grade_rad);

}  // namespace wb
