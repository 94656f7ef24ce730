#pragma once
/// @file
/// Physical constants and the unit conversions used at the edges (files, CAN scaling).
/// Everything inside weighbridge is SI: m, s, kg, N, N·m, rad, rad/s.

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

}  // namespace wb
