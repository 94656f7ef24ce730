#include "road_profiles/road_track.hpp"

#include <algorithm>
#include <cmath>

#include "core/units.hpp"

namespace wb {

RoadTrack::RoadTrack(const RoadPlace& place)
    : sin_lat_((place.validate(), std::sin(place.start_latitude_deg * kDegToRad))),
      cos_lat_(std::cos(place.start_latitude_deg * kDegToRad)),
      sin_heading_(std::sin(place.heading_deg * kDegToRad)),
      cos_heading_(std::cos(place.heading_deg * kDegToRad)),
      longitude_deg_(place.start_longitude_deg) {}

GeoPosition RoadTrack::position(double horizontal_m) const {
  const double delta = horizontal_m / kEarthRadiusM;
  const double sin_d = std::sin(delta), cos_d = std::cos(delta);
  const double sin_lat = sin_lat_ * cos_d + cos_lat_ * sin_d * cos_heading_;
  const double lat = std::asin(std::clamp(sin_lat, -1.0, 1.0));
  double lon = longitude_deg_ + std::atan2(sin_heading_ * sin_d * cos_lat_, cos_d - sin_lat_ * sin_lat) / kDegToRad;
  if (lon >= 180.0 || lon < -180.0) lon -= 360.0 * std::floor((lon + 180.0) / 360.0);
  return {lat / kDegToRad, lon};
}

}  // namespace wb
