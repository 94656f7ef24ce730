#include "road_profiles/road.hpp"

#include <cmath>

#include "core/parameter_check.hpp"

namespace wb {

Road Road::constant_grade(double grade_rad, Surface surface) {
  return Road(LinearTable({0.0}, {grade_rad}), std::move(surface));
}

Road Road::grade_table(std::vector<double> distance_m, std::vector<double> grade_rad, Surface surface) {
  return Road(LinearTable(std::move(distance_m), std::move(grade_rad)), std::move(surface));
}

void RoadPlace::validate() const {
  require_in("road.start_latitude_deg", start_latitude_deg, Interval::closed(-85.0, 85.0));
  require_in("road.start_longitude_deg", start_longitude_deg, Interval::closed(-180.0, 180.0));
  require_in("road.heading_deg", heading_deg, Interval::closed_open(0.0, 360.0));
}

Road Road::with_place(const RoadPlace& place) const {
  place.validate();
  Road placed = *this;
  placed.place_ = place;
  return placed;
}

double grade_pct_to_rad(double grade_pct) { return std::atan(grade_pct / 100.0); }

double grade_rad_to_pct(double grade_rad) { return 100.0 * std::tan(grade_rad); }

}  // namespace wb
