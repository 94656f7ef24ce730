#include "plant/vehicle_params.hpp"

#include <algorithm>
#include <cmath>

#include "core/parameter_check.hpp"
#include "core/units.hpp"

namespace wb {

void BodyParams::validate() const {
  check_range("body.mass_kg", mass_kg, 100.0, 200000.0);
  check_range("body.rolling_resistance_coeff", rolling_resistance_coeff, 0.0, 0.1);
  check_range("body.drag_area_m2", drag_area_m2, 0.0, 50.0);
  check_range("body.air_density_kgpm3", air_density_kgpm3, 0.5, 2.0);
  check_range("body.wheel_radius_m", wheel_radius_m, 0.1, 2.0);
  check_range("body.wheel_inertia_kgm2", wheel_inertia_kgm2, 0.0, 1000.0);
  check_range("body.max_brake_force_n", max_brake_force_n, 0.0, 2e6);
}

void VehicleParams::validate() const {
  body.validate();
  driveline.validate();
}

}  // namespace wb

namespace wb {

double calc_startable_grade_rad(const VehicleParams& params) {
  const Driveline driveline(params.driveline);
  const double launch_speed = params.driveline.engine.launch_speed_radps;
  const double wheel_speed = launch_speed / driveline.overall_ratio(1);  // where the clutch would lock
  const double force_n =
      driveline.evaluate(ClutchState::kSlipping, 1, wheel_speed, 1.0).wheel_torque_nm / params.body.wheel_radius_m;
  // sin θ + C_r·cos θ = √(1 + C_r²)·sin(θ + atan C_r)
  const double c_r = params.body.rolling_resistance_coeff;
  const double share = force_n / (params.body.mass_kg * kGravity * std::sqrt(1.0 + c_r * c_r));
  return std::asin(std::min(share, 1.0)) - std::atan(c_r);
}

}  // namespace wb
