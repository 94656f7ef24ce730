#include "plant/vehicle_params.hpp"

#include "core/parameter_check.hpp"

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
