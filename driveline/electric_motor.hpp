#pragma once
/// @file
/// A traction motor with its inverter: a torque and power envelope for driving and for generating,
/// and an efficiency between the electromagnetic torque the inverter reports and the shaft.
///
/// @system ElectricMotor (a PrimeMover)
/// inputs:  speed ω [rad/s], demand d ∈ [0, 1] (the pedal, lagged by torque_lag_s in the plant)
/// output:  shaft torque [N·m]
/// params:  ElectricMotorParams
/// T_max(ω) = min(T_peak, P_max/ω),  T_regen(ω) = min(T_regen,peak, P_regen/ω),  T_shaft = d·T_max(ω)
/// electromagnetic torque T_em = T_shaft/η(ω) driving, T_shaft·η(ω) generating (the inverter reports T_em)

#include <vector>

#include "core/linear_table.hpp"
#include "driveline/prime_mover.hpp"

namespace wb {

/// Parameters of a traction motor. SI units.
struct ElectricMotorParams {
  double peak_torque_nm = 0.0;          ///< T_peak, driving [N·m] > 0
  double peak_power_w = 0.0;            ///< P_max, driving [W] > 0
  double regen_peak_torque_nm = 0.0;    ///< T_regen,peak, generating [N·m] ≥ 0
  double regen_peak_power_w = 0.0;      ///< P_regen, generating [W] ≥ 0
  double max_speed_radps = 0.0;         ///< top speed [rad/s]; no torque above it
  std::vector<double> efficiency_speed_radps;  ///< breakpoints of the efficiency map [rad/s], increasing
  std::vector<double> efficiency;       ///< η between T_em and the shaft at each breakpoint (0, 1]
  double torque_lag_s = 0.0;            ///< first-order lag of the torque behind the pedal [s]
  double inertia_kgm2 = 0.0;            ///< rotor inertia [kg·m²]

  /// Throws InputError naming the first parameter that is NaN or outside its domain.
  void validate() const;
};

/// A traction motor built once from its parameters.
class ElectricMotor final : public PrimeMover {
 public:
  /// Validates and keeps the parameters.
  explicit ElectricMotor(ElectricMotorParams params);

  double shaft_torque_nm(double speed_radps, double demand) const override;
  /// T_em − T_shaft: the losses between the torque the inverter reports and the shaft.
  double internal_loss_torque_nm(double speed_radps, double shaft_torque_nm) const override;
  double regen_capacity_nm(double speed_radps) const override;
  double inertia_kgm2() const override { return params_.inertia_kgm2; }
  double idle_speed_radps() const override { return 0.0; }
  double torque_lag_s() const override { return params_.torque_lag_s; }

  /// η(ω) between the electromagnetic torque and the shaft.
  double efficiency(double speed_radps) const { return efficiency_(speed_radps); }
  /// The parameters.
  const ElectricMotorParams& params() const { return params_; }

 private:
  ElectricMotorParams params_;
  LinearTable efficiency_;
};

}  // namespace wb
