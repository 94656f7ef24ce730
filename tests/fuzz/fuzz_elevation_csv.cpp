/// @file
/// libFuzzer target of the road elevation file reader (road_profiles/road_profiles.hpp): bad input
/// must end in InputError; an accepted file, unsmoothed and smoothed over 50 m, gives a grade table
/// the Road accepts, increasing and within ±40 %, whose geometry has finite heights.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "road_profiles/road.hpp"
#include "road_profiles/road_geometry.hpp"
#include "road_profiles/road_profiles.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const double smoothing_m : {0.0, 50.0}) {
    try {
      const wb::GradeProfile p = wb::parse_elevation_profile(text, "fuzz.csv", smoothing_m);
      if (p.distance_m.empty() || p.distance_m.size() != p.grade_rad.size()) __builtin_trap();
      for (std::size_t i = 0; i < p.grade_rad.size(); ++i) {
        if (!(std::abs(std::tan(p.grade_rad[i])) <= 0.4 + 1e-12)) __builtin_trap();
        if (i > 0 && !(p.distance_m[i] > p.distance_m[i - 1])) __builtin_trap();
      }
      const wb::RoadGeometry geometry(wb::Road::grade_table(p.distance_m, p.grade_rad));  // InternalError: a finding
      if (!std::isfinite(geometry.point(p.distance_m.back()).y_m)) __builtin_trap();
    } catch (const wb::InputError&) {
    }
  }
  return 0;
}
