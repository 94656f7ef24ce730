#pragma once
/// @file
/// Where on the earth a point of the road lies: the road runs straight from its start along its
/// heading (road.hpp, RoadPlace), so its ground track is a great circle of a spherical earth.
///
/// @system RoadTrack
/// inputs:  X, the horizontal distance from the road's start along its heading [m]
/// outputs: latitude φ and longitude λ [deg]
/// params:  RoadPlace (φ₁, λ₁, heading θ); R = 6 371 000 m (kEarthRadiusM, the mean radius)
/// The great-circle destination, δ = X/R:
///   φ = asin(sin φ₁·cos δ + cos φ₁·sin δ·cos θ),  λ = λ₁ + atan2(sin θ·sin δ·cos φ₁, cos δ − sin φ₁·sin φ)
/// (e.g. [Veness, Movable Type, "Destination point given distance and bearing"]); λ wrapped to [−180, 180).

#include "road_profiles/road.hpp"

namespace wb {

/// A place on the earth [deg].
struct GeoPosition {
  double latitude_deg = 0.0;   ///< north positive
  double longitude_deg = 0.0;  ///< east positive, [−180, 180)
};

/// The ground track of a straight road (see the file comment).
class RoadTrack {
 public:
  /// The track of a road placed at `place` (validated).
  explicit RoadTrack(const RoadPlace& place);
  /// The position X metres along the heading from the start (negative: behind it).
  GeoPosition position(double horizontal_m) const;

 private:
  double sin_lat_, cos_lat_, sin_heading_, cos_heading_;
  double longitude_deg_;
};

}  // namespace wb
