#include "drivers/speed_profile_driver.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "core/units.hpp"

namespace wb {

void SpeedProfileDriverParams::validate() const {
  check_range("driver.speed_gain_per_s", speed_gain_per_s, 0.0, 100.0);
  check_range("driver.integral_gain_per_s2", integral_gain_per_s2, 0.0, 100.0);
  check_range("driver.accel_window_s", accel_window_s, 0.01, 10.0);
  if (transmission != Transmission::kSingleSpeed) shifting.validate();
  check_range("driver.declutch_speed_radps", declutch_speed_radps, 0.0, 1e4);
  check_range("driver.stop_speed_mps", stop_speed_mps, 0.0, 10.0);
  check_range("driver.hold_brake_demand", hold_brake_demand, 0.0, 1.0);
  check_range("driver.mass_kg", mass_kg, 100.0, 200000.0);
  check_range("driver.rolling_resistance_coeff", rolling_resistance_coeff, 0.0, 0.1);
  check_range("driver.drag_area_m2", drag_area_m2, 0.0, 50.0);
  check_range("driver.air_density_kgpm3", air_density_kgpm3, 0.5, 2.0);
  check_range("driver.max_brake_force_n", max_brake_force_n, 1.0, 2e6);
  if (engine_speed_per_speed.empty()) throw InputError("driver.engine_speed_per_speed is empty; expected one per gear");
  check_values("driver.engine_speed_per_speed", engine_speed_per_speed, 1e-3, 1e4);
}

namespace {

std::unique_ptr<ShiftStrategy> make_shift_strategy(const SpeedProfileDriverParams& p) {
  if (p.transmission == Transmission::kSingleSpeed) return std::make_unique<SingleSpeed>();
  return std::make_unique<EngineSpeedShifting>(p.shifting, p.engine_speed_per_speed);
}

}  // namespace

SpeedProfileDriver::SpeedProfileDriver(SpeedProfileDriverParams params, const DriveCycle& cycle)
    : params_((params.validate(), std::move(params))), cycle_(cycle), shift_strategy_(make_shift_strategy(params_)) {}

Controls SpeedProfileDriver::calc_controls(const DriverView& view, double dt_s) {
  Controls c;
  const double target = cycle_.speed_mps(view.t_s + dt_s);
  if (target <= 0.0 && view.speed_mps < params_.stop_speed_mps) {
    // Standing or coming to a stop: clutch down (a manual box), first gear ready, brake held.
    shift_strategy_->restart();
    error_integral_ = 0.0;
    c.clutch_depressed = uses_clutch_pedal();
    c.gear_request = 1;
    c.brake_demand = params_.hold_brake_demand;
    last_pedal_ = 0.0;
    return c;
  }
  c.gear_request = shift_strategy_->choose_gear(view, last_pedal_);
  // A manual shift is made with the clutch pedal down, from the request to the end of the shift.
  c.clutch_depressed = uses_clutch_pedal() && (view.shifting || (view.gear > 0 && c.gear_request != view.gear));

  const double m = params_.mass_kg;
  const double error = target - view.speed_mps;
  const double resistance = params_.rolling_resistance_coeff * m * kGravity * std::cos(view.grade_rad) +
                            0.5 * params_.air_density_kgpm3 * params_.drag_area_m2 * view.speed_mps * view.speed_mps +
                            m * kGravity * std::sin(view.grade_rad);
  const double accel = cycle_.accel_mps2(view.t_s, params_.accel_window_s) + params_.speed_gain_per_s * error +
                       params_.integral_gain_per_s2 * error_integral_;
  const double wanted = m * accel + resistance;

  const double up = view.wheel_force_pedal_up_n;
  const double down = view.wheel_force_pedal_down_n;
  bool saturated = true;  // with no pull (open clutch, a shift) nothing acts: hold the integral
  if (wanted >= up) {
    if (down > up) {
      const double pedal = (wanted - up) / (down - up);
      c.accelerator_pedal = std::clamp(pedal, 0.0, 1.0);
      saturated = pedal > 1.0;
    }
  } else {
    const double brake = (up - wanted) / params_.max_brake_force_n;
    c.brake_demand = std::clamp(brake, 0.0, 1.0);
    saturated = brake > 1.0;
  }
  if (!saturated) error_integral_ += error * dt_s;  // anti-windup: integrate only while the controls can act
  // Braking or coasting down to a stop in first, the driver declutches before the engine falls to idle.
  if (uses_clutch_pedal() && view.gear == 1 && wanted < up && view.engine_speed_radps < params_.declutch_speed_radps) {
    c.clutch_depressed = true;
  }
  last_pedal_ = c.accelerator_pedal;
  return c;
}

}  // namespace wb
