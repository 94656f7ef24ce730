#pragma once
/// @file
/// Physical constants and the unit conversions used at the edges (files, CAN scaling).
/// Everything inside weighbridge is SI: m, s, kg, N, N·m, rad, rad/s.

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace wb {

/// Standard gravity [m/s²].
inline constexpr double kGravity = 9.80665;
/// π, spelled once.
inline constexpr double kPi = 3.14159265358979323846;
/// rpm → rad/s.
inline constexpr double kRpmToRadPerS = kPi / 30.0;
/// km/h → m/s.
inline constexpr double kKmhToMps = 1.0 / 3.6;
/// degrees → rad.
inline constexpr double kDegToRad = kPi / 180.0;
/// percent → fraction.
inline constexpr double kPercent = 0.01;
/// The earth's mean radius [m]: the spherical earth of GNSS errors and of a road's track.
inline constexpr double kEarthRadiusM = 6371000.0;

/// The shortest decimal in file units that converts back into exactly `si` through `to_si` (the
/// loader's conversion), so a file written from SI values reads back to the same run and still reads
/// as a person would write it (1.8 km/h, not 1.7999999999999998). The plain inverse can miss by an
/// ulp; then the doubles next to it are tried in turn.
template <typename ToFile, typename ToSi>
double exact_file_value(double si, ToFile to_file, ToSi to_si) {
  const auto shortest = [&](double x) {  // x rounded to the fewest significant digits that still convert back
    char text[32];
    for (int digits = 1; digits <= 17; ++digits) {
      std::snprintf(text, sizeof text, "%.*g", digits, x);
      const double candidate = std::strtod(text, nullptr);
      if (to_si(candidate) == si) return candidate;
    }
    return x;
  };
  const double first = to_file(si);
  double up = first, down = first;
  for (int i = 0; i < 64; ++i) {
    if (to_si(up) == si) return shortest(up);
    if (to_si(down) == si) return shortest(down);
    up = std::nextafter(up, HUGE_VAL);
    down = std::nextafter(down, -HUGE_VAL);
  }
  return first;  // no double converts back exactly: the nearest is the best a file can say
}

/// exact_file_value() for a unit the loader multiplies by `si_per_unit` (kRpmToRadPerS, kKmhToMps, kPercent).
inline double exact_in_units(double si, double si_per_unit) {
  return exact_file_value(si, [&](double x) { return x / si_per_unit; }, [&](double x) { return x * si_per_unit; });
}

}  // namespace wb
