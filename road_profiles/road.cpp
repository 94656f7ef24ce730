#include "road_profiles/road.hpp"

#include <cmath>

namespace wb {

Road Road::constant_grade(double grade_rad, Surface surface) {
  return Road(LinearTable({0.0}, {grade_rad}), std::move(surface));
}

Road Road::grade_table(std::vector<double> distance_m, std::vector<double> grade_rad, Surface surface) {
  return Road(LinearTable(std::move(distance_m), std::move(grade_rad)), std::move(surface));
}

double grade_pct_to_rad(double grade_pct) { return std::atan(grade_pct / 100.0); }

double grade_rad_to_pct(double grade_rad) { return 100.0 * std::tan(grade_rad); }

}  // namespace wb
