#pragma once
/// @file
/// The torque the engine's accessories take at the crank, changing over time as a truck's do: a
/// steady part (alternator, water and steering pumps) and two that switch on and off (air
/// compressor, cooling fan). It is not on the bus: a calibration can only guess it.
///
/// @system AccessoryLoad
/// input:   time t [s]
/// output:  accessory torque T_acc(t) [N·m]
/// params:  AccessoryLoadParams
/// T_acc(t) = T_base + Σ_cycles T_c·[(t − t_c) mod P_c < on_c]   (each cycle on for on_c of every P_c, from t_c)

#include <array>

namespace wb {

/// A load that is on for `on_s` of every `period_s`, the first time from `start_s`.
struct AccessoryCycle {
  double torque_nm = 0.0;  ///< torque while on [N·m] ≥ 0
  double period_s = 0.0;   ///< period of the cycle [s] > 0 (ignored when the torque is 0)
  double on_s = 0.0;       ///< time on in each period [s], in [0, period_s]
  double start_s = 0.0;    ///< time it first switches on [s] ≥ 0
};

/// Parameters of the accessory load. SI units.
struct AccessoryLoadParams {
  double base_torque_nm = 0.0;  ///< always taken [N·m] ≥ 0
  AccessoryCycle compressor;    ///< air compressor
  AccessoryCycle fan;           ///< cooling fan

  /// Throws InputError naming the first parameter that is NaN or outside its domain.
  void validate() const;
  /// The largest torque it can take at once [N·m].
  double peak_torque_nm() const { return base_torque_nm + compressor.torque_nm + fan.torque_nm; }
  /// This load with every torque multiplied by `scale`.
  AccessoryLoadParams scaled(double scale) const;
};

/// The accessory load over time.
class AccessoryLoad {
 public:
  /// Validates the parameters.
  explicit AccessoryLoad(AccessoryLoadParams params);
  /// T_acc(t) [N·m].
  double torque_nm(double t_s) const;
  /// The first time after t at which T_acc jumps (+∞ if never): the plant stops its step there.
  double next_change_s(double t_s) const;
  /// The parameters.
  const AccessoryLoadParams& params() const { return params_; }

 private:
  AccessoryLoadParams params_;
};

}  // namespace wb
