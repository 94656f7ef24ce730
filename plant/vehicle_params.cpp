#include "plant/vehicle_params.hpp"

#include <algorithm>
#include <cmath>

#include "core/parameter_check.hpp"
#include "core/units.hpp"

namespace wb {

void BodyParams::validate() const {
  check_range("body.mass_kg", mass_kg, 100.0, 200000.0);
  check_range("body.drag_area_m2", drag_area_m2, 0.0, 50.0);
  check_range("body.air_density_kgpm3", air_density_kgpm3, 0.5, 2.0);
  check_range("body.max_brake_force_n", max_brake_force_n, 0.0, 2e6);
  require_in("body.driven_axle_load_share", driven_axle_load_share, Interval::open_closed(0.0, 1.0));
  check_range("body.cg_height_m", cg_height_m, 0.0, 5.0);
  check_range("body.wheelbase_m", wheelbase_m, cg_height_m > 0.0 ? 0.5 : 0.0, 20.0);
}

void TrailerParams::validate() const {
  check_range("trailer.mass_kg", mass_kg, 100.0, 200000.0);
  check_range("trailer.rolling_resistance_coeff", rolling_resistance_coeff, 0.0, 0.1);
  check_range("trailer.rolling_resistance_per_mps", rolling_resistance_per_mps, 0.0, 0.01);
  check_range("trailer.max_brake_force_n", max_brake_force_n, 0.0, 2e6);
  check_range("trailer.coupling_play_m", coupling_play_m, 0.0, 0.2);
  check_range("trailer.coupling_stiffness_n_per_m", coupling_stiffness_n_per_m, 1e3, 1e10);
  check_range("trailer.coupling_damping_ns_per_m", coupling_damping_ns_per_m, 0.0, 1e8);
}

void VehicleParams::validate() const {
  body.validate();
  make_running_gear(running_gear);  // validates it
  driveline.validate();
  if (trailer) trailer->validate();
}

double running_gear_radius_m(const RunningGearParams& params) { return make_running_gear(params)->radius_m(); }

double running_gear_inertia_kgm2(const RunningGearParams& params) { return make_running_gear(params)->inertia_kgm2(); }

double calc_startable_grade_rad(const VehicleParams& params) {
  const Driveline driveline(params.driveline);
  const std::unique_ptr<RunningGear> gear = make_running_gear(params.running_gear);
  const double start_speed = params.driveline.clutch ? params.driveline.clutch->launch_speed_radps : 0.0;
  const double input_nm = std::max(0.0, driveline.prime_mover().max_torque_nm(start_speed) -
                                            driveline.accessories().params().base_torque_nm);
  const double force_n = driveline.wheel_torque_nm(input_nm, 1) / gear->radius_m();
  // sin θ + f·cos θ = √(1 + f²)·sin(θ + atan f)
  const double f = gear->resistance_coefficient(0.0, known_surfaces().front());
  const double share = force_n / (params.total_mass_kg() * kGravity * std::sqrt(1.0 + f * f));
  return std::asin(std::min(share, 1.0)) - std::atan(f);
}

}  // namespace wb
