#pragma once
/// @file
/// A driveline assembled from the parts a vehicle file names: a prime mover (diesel engine or
/// electric motor), a launch clutch or none, a gearbox (manual, automated or a single reduction),
/// the shafts with their compliance, the final drive, a retarder, regenerative braking, and the
/// accessories. The plant (plant/longitudinal_plant.hpp) couples it to the vehicle body.
///
/// @system Driveline
/// The torque path, R = i_g·i_0 and η = η_g·η_0 in gear g:
///   wheel torque of an input torque T_in:  T_w = T_in·R·η when driving (T_in ≥ 0), T_in·R/η when the
///   wheels drive (the losses always take from the flow)           ([RTME 2023] eq. 3-7)
///   input torque a wheel-side shaft torque T_s asks: T_s/(R·η) for T_s ≥ 0, T_s·η/R otherwise
/// Retarder at the gearbox output: T_ret ≤ T_ret,max·min(1, ω_o/ω_full)² (a hydraulic retarder's
/// torque rises with the square of its speed up to its limit), at the wheels ×i_0/η_0.
/// Regenerative braking: the motor generates at most its regen capacity, none below the cut-off
/// speed, rising linearly to full at full_speed_mps.

#include <memory>
#include <optional>
#include <variant>

#include "driveline/accessory_load.hpp"
#include "driveline/diesel_engine.hpp"
#include "driveline/electric_motor.hpp"
#include "driveline/gearbox.hpp"
#include "driveline/prime_mover.hpp"

namespace wb {

/// A launch clutch between prime mover and gearbox.
struct ClutchParams {
  double launch_speed_radps = 0.0;  ///< speed held while the clutch slips at launch [rad/s], above idle
  bool pedal_operated = true;       ///< the driver's pedal (CCVS1 clutch switch); false: the gearbox actuates it
};

/// Torsional compliance of the shafts (propeller and drive shafts), referred to the wheels.
struct ShaftParams {
  double stiffness_nm_per_rad = 0.0;  ///< k [N·m/rad]; 0: rigid
  double damping_nms_per_rad = 0.0;   ///< c [N·m·s/rad]
  /// True when the shafts twist (k > 0).
  bool compliant() const { return stiffness_nm_per_rad > 0.0; }
};

/// A hydraulic retarder on the gearbox output.
struct RetarderParams {
  double max_torque_nm = 0.0;            ///< T_ret,max at the gearbox output [N·m]
  double full_torque_speed_radps = 0.0;  ///< ω_full: output speed from which the full torque is available [rad/s]
};

/// Regenerative braking of an electric drive.
struct RegenParams {
  double coast_torque_nm = 0.0;  ///< motor braking torque with the pedal released and no brake [N·m] ≥ 0
  double cutoff_speed_mps = 0.0; ///< no regeneration below this speed [m/s]
  double full_speed_mps = 0.0;   ///< full regeneration from this speed on [m/s], above the cut-off
};

/// The prime mover's parameters, of either kind.
using PrimeMoverParams = std::variant<DieselEngineParams, ElectricMotorParams>;

/// Parameters of the whole driveline.
struct DrivelineParams {
  PrimeMoverParams prime_mover;                        ///< engine or motor
  std::optional<ClutchParams> clutch;                  ///< none: the prime mover stays connected in gear
  GearboxParams gearbox = GearboxParams::direct_drive();  ///< no gearbox: a direct drive
  ShaftParams shafts;                                  ///< rigid unless a stiffness is given
  double final_drive_ratio = 1.0;                      ///< i_0 [-]
  double final_drive_efficiency = 1.0;                 ///< η_0 [-]
  std::optional<RetarderParams> retarder;              ///< an endurance brake on the gearbox output
  std::optional<RegenParams> regen;                    ///< regenerative braking (an electric motor only)
  AccessoryLoadParams accessories;                     ///< taken at the crank

  /// Throws InputError naming the first parameter that is NaN or outside its domain, or a
  /// combination the parts cannot make: a clutch whose launch speed the engine cannot pull at,
  /// accessories above the idle torque, regeneration without a motor.
  void validate() const;
};

/// The parts built once from their parameters; the gearbox holds the only discrete state.
class Driveline {
 public:
  /// Validates the parameters and builds the prime mover.
  explicit Driveline(DrivelineParams params);

  /// The engine or motor.
  const PrimeMover& prime_mover() const { return *prime_mover_; }
  /// The gearbox (its state changes with requests).
  Gearbox& gearbox() { return gearbox_; }
  /// The gearbox, read only.
  const Gearbox& gearbox() const { return gearbox_; }
  /// The accessories.
  const AccessoryLoad& accessories() const { return accessories_; }
  /// R = i_g·i_0 of forward gear g.
  double overall_ratio(int gear) const { return gearbox_.ratio(gear) * params_.final_drive_ratio; }
  /// η = η_g·η_0 of forward gear g.
  double efficiency(int gear) const { return gearbox_.efficiency(gear) * params_.final_drive_efficiency; }
  /// T_w of an input torque T_in in gear g (see the file comment).
  double wheel_torque_nm(double input_torque_nm, int gear) const;
  /// The input torque a wheel-side shaft torque asks in gear g (see the file comment).
  double input_torque_nm(double wheel_torque_nm, int gear) const;
  /// Largest retarder braking torque at the wheels at wheel speed ω_w [N·m] (0 without a retarder).
  double retarder_capacity_nm(double wheel_speed_radps) const;
  /// Share of the full regeneration available at vehicle speed v [0, 1] (0 without regeneration).
  double regen_share(double speed_mps) const;
  /// The parameters.
  const DrivelineParams& params() const { return params_; }

 private:
  DrivelineParams params_;
  std::unique_ptr<PrimeMover> prime_mover_;
  Gearbox gearbox_;
  AccessoryLoad accessories_;
};

/// The prime mover of `params`, built (validated).
std::unique_ptr<PrimeMover> make_prime_mover(const PrimeMoverParams& params);

}  // namespace wb
