#pragma once
/// @file
/// Engine, clutch, gearbox and final drive as one quasi-static torque path (first form: rigid
/// shafts; compliant shafts come with the multibody plant).
///
/// @system Driveline
/// inputs:  clutch state, wheel speed ω_w [rad/s], accelerator pedal p [0, 1]
/// outputs: torque at the driven wheels T_w [N·m], engine speed ω_e [rad/s], engine net torque
///          T_net [N·m], driveline inertia reflected to the wheel axis J_d [kg·m²]
/// params:  DrivelineParams
/// Locked:   ω_e = R·ω_w,  T_w = (T_net(ω_e, p) − T_acc)·R·η^s,  s = +1 driving, −1 motoring
///           J_d = (J_e + J_gb)·R²                       (R = i_g·i_0, η = η_g·η_0; [RTME 2023] eq. 3-7)
/// Slipping: ω_e = ω_launch (the driver holds launch speed), T_w = max(0, T_net − T_acc)·R·η,
///           J_d = J_gb·R²
/// Open:     T_w = 0, J_d = 0; the idle governor covers the accessories (T_net = T_acc)

#include "driveline/engine.hpp"
#include "driveline/gearbox.hpp"

namespace wb {

/// Parameters of the whole driveline.
struct DrivelineParams {
  EngineParams engine;                  ///< engine map
  GearboxParams gearbox;                ///< gearbox
  double final_drive_ratio = 1.0;       ///< i_0 [-]
  double final_drive_efficiency = 1.0;  ///< η_0 [-]
  double accessory_torque_nm = 0.0;     ///< torque the accessories take at the crank [N·m], ≥ 0

  /// Throws InputError naming the first parameter that is NaN or outside its domain, or an
  /// accessory torque the engine could not carry at idle.
  void validate() const;
};

/// How the clutch couples engine and gearbox.
enum class ClutchState { kOpen, kSlipping, kLocked };

/// The driveline's response at one instant.
struct DrivelineOutput {
  double wheel_torque_nm = 0.0;         ///< torque on the driven wheels [N·m]
  double engine_speed_radps = 0.0;      ///< crankshaft speed [rad/s]
  double engine_torque_nm = 0.0;        ///< engine net brake torque [N·m]
  double reflected_inertia_kgm2 = 0.0;  ///< driveline inertia moving with the wheels, at the wheel axis [kg·m²]
};

/// A driveline built once from its parameters; the gearbox holds the only discrete state.
class Driveline {
 public:
  /// Validates the parameters.
  explicit Driveline(DrivelineParams params);

  /// Torque, speeds and inertia for a clutch state, wheel speed and pedal. `gear` is the engaged
  /// gear (ignored when open).
  DrivelineOutput evaluate(ClutchState clutch, int gear, double wheel_speed_radps, double pedal) const;
  /// R = i_g·i_0 of forward gear g.
  double overall_ratio(int gear) const { return gearbox_.ratio(gear) * params_.final_drive_ratio; }
  /// η = η_g·η_0 of forward gear g.
  double efficiency(int gear) const { return gearbox_.efficiency(gear) * params_.final_drive_efficiency; }
  /// The engine map.
  const Engine& engine() const { return engine_; }
  /// The gearbox (its state changes with requests).
  Gearbox& gearbox() { return gearbox_; }
  /// The gearbox, read only.
  const Gearbox& gearbox() const { return gearbox_; }
  /// The parameters.
  const DrivelineParams& params() const { return params_; }

 private:
  DrivelineParams params_;
  Engine engine_;
  Gearbox gearbox_;
};

}  // namespace wb
