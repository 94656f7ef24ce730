#pragma once
/// @file
/// A driver who follows a drive cycle's target speed: feed-forward of the force the target needs
/// plus a PI loop on the speed error, gear changes on engine speed, the brake when the engine's drag
/// is not enough, and the clutch at standstill.
///
/// @system SpeedProfileDriver
/// input:   DriverView (what a driver sees and feels)
/// output:  Controls
/// state:   integral of the speed error, time of the last shift
/// F_des = m·(a_ref + k_p·e + k_i·∫e) + C_r·m·g·cos θ + ½ρ·C_dA·v² + m·g·sin θ,  e = v_ref − v;
/// the pedal maps F_des linearly between the wheel forces at pedal up and pedal down.

#include <vector>

#include "core/controls.hpp"
#include "drivers/drive_cycle.hpp"

namespace wb {

/// What the driver sees (speedometer, tachometer, gear, the road) and feels (the pull of the engine).
struct DriverView {
  double t_s = 0.0;                  ///< time [s]
  double speed_mps = 0.0;            ///< vehicle speed [m/s]
  double engine_speed_radps = 0.0;   ///< engine speed [rad/s]
  int gear = 0;                      ///< engaged gear, 0 in neutral or while shifting
  bool shifting = false;             ///< a shift is under way
  double grade_rad = 0.0;            ///< road grade under the vehicle [rad]
  double wheel_force_pedal_up_n = 0.0;    ///< wheel force with the pedal up now [N]
  double wheel_force_pedal_down_n = 0.0;  ///< wheel force with the pedal down now [N]
};

/// The driver's habits and what the driver believes of the vehicle. SI units.
struct SpeedProfileDriverParams {
  double speed_gain_per_s = 0.6;       ///< k_p: acceleration asked per speed error [1/s]
  double integral_gain_per_s2 = 0.06;  ///< k_i [1/s²]
  double accel_window_s = 1.0;         ///< half window of the target-acceleration difference [s]
  double upshift_speed_radps = 0.0;    ///< engine speed above which the driver shifts up [rad/s]
  double downshift_speed_radps = 0.0;  ///< engine speed below which the driver shifts down [rad/s]
  double min_shift_interval_s = 2.0;   ///< time between two shifts at least [s]
  double stop_speed_mps = 0.5;         ///< below this, with a target of 0, the driver stops and holds [m/s]
  double hold_brake_demand = 0.3;      ///< brake demand that holds the vehicle at standstill [0, 1]
  double mass_kg = 0.0;                ///< mass the driver reckons with [kg]
  double rolling_resistance_coeff = 0.0;  ///< C_r the driver reckons with [-]
  double drag_area_m2 = 0.0;           ///< C_dA the driver reckons with [m²]
  double air_density_kgpm3 = 1.2;      ///< ρ [kg/m³]
  double max_brake_force_n = 0.0;      ///< brake force at full demand [N]
  std::vector<double> engine_speed_per_speed;  ///< ω_e/v in each gear, first gear first [rad/m]

  /// Throws InputError naming the first parameter that is NaN or outside its domain.
  void validate() const;
};

/// Follows a drive cycle.
class SpeedProfileDriver {
 public:
  /// Validates the parameters; `cycle` must outlive the driver.
  SpeedProfileDriver(SpeedProfileDriverParams params, const DriveCycle& cycle);

  /// The controls for the coming tick of length dt.
  Controls calc_controls(const DriverView& view, double dt_s);
  /// The cycle's target speed at t [m/s].
  double target_speed_mps(double t_s) const { return cycle_.speed_mps(t_s); }

 private:
  int choose_gear(const DriverView& view);
  int gear_count() const { return static_cast<int>(params_.engine_speed_per_speed.size()); }

  SpeedProfileDriverParams params_;
  const DriveCycle& cycle_;
  double error_integral_ = 0.0;
  double last_shift_s_ = -1e9;
  int selected_gear_ = 0;
};

}  // namespace wb
