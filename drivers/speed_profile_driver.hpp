#pragma once
/// @file
/// A driver who follows a drive cycle's target speed: feed-forward of the force the target needs
/// plus a PI loop on the speed error, gears from a shift strategy (drivers/shift_strategy.hpp), the
/// brake when the driveline's drag is not enough, and, with a manual box, the clutch pedal at
/// standstill, through each shift and when braking to a stop in first.
///
/// @system SpeedProfileDriver
/// input:   DriverView (what a driver sees and feels)
/// output:  Controls
/// state:   integral of the speed error, time of the last shift
/// F_des = m·(a_ref + k_p·e + k_i·∫e) + C_r·m·g·cos θ + ½ρ·C_dA·v² + m·g·sin θ,  e = v_ref − v;
/// the pedal maps F_des linearly between the wheel forces at pedal up and pedal down.

#include <memory>
#include <vector>

#include "core/controls.hpp"
#include "core/units.hpp"
#include "drivers/drive_cycle.hpp"
#include "drivers/shift_strategy.hpp"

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
  ShiftSchedule shifting;              ///< when to shift (ignored for a single reduction)
  Transmission transmission = Transmission::kManual;  ///< who shifts, and whether the driver has a clutch pedal
  double declutch_speed_radps = 0.0;   ///< manual: braking in first, the clutch goes down below this engine speed [rad/s]
  double stop_speed_mps = 1.8 * kKmhToMps;  ///< below this, with a target of 0, the driver stops and holds [m/s]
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
  SpeedProfileDriver(const SpeedProfileDriver&) = delete;
  SpeedProfileDriver& operator=(const SpeedProfileDriver&) = delete;

  /// The controls for the coming tick of length dt.
  Controls calc_controls(const DriverView& view, double dt_s);
  /// The payload changed by `delta_kg` (the driver saw it go on or off): the mass reckoned with.
  void add_payload(double delta_kg) { params_.mass_kg += delta_kg; }
  /// The cycle's target speed at t [m/s].
  double target_speed_mps(double t_s) const { return cycle_.speed_mps(t_s); }

 private:
  bool uses_clutch_pedal() const { return params_.transmission == Transmission::kManual; }

  SpeedProfileDriverParams params_;
  const DriveCycle& cycle_;
  std::unique_ptr<ShiftStrategy> shift_strategy_;
  double error_integral_ = 0.0;
  double last_pedal_ = 0.0;
};

}  // namespace wb
