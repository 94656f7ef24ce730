#pragma once
/// @file
/// What turns a driveline: a diesel engine (driveline/diesel_engine.hpp) or an electric motor
/// (driveline/electric_motor.hpp). The plant, the driver's feel and the nominal vehicle see it
/// only through this interface.
///
/// @system PrimeMover
/// inputs:  shaft speed ω [rad/s], demand d ∈ [0, 1] (fuelling or torque request: the pedal, lagged)
/// outputs: shaft torque T [N·m] (positive driving), the torque its controller reports beside it,
///          its capacity as a generator
/// params:  those of the kind

namespace wb {

/// A source of shaft torque (see the file comment).
class PrimeMover {
 public:
  virtual ~PrimeMover() = default;
  /// Net torque at the shaft at speed ω and demand d [N·m]: what drives the clutch or gearbox.
  virtual double shaft_torque_nm(double speed_radps, double demand) const = 0;
  /// What the controller adds to the shaft torque when it reports its torque on the bus [N·m] ≥ 0:
  /// an engine reports indicated torque (shaft + friction), a motor its electromagnetic torque
  /// (shaft + its losses when driving, shaft − losses' share when generating).
  virtual double internal_loss_torque_nm(double speed_radps, double shaft_torque_nm) const = 0;
  /// Largest braking torque it can take at its shaft as a generator [N·m] ≥ 0 (an engine: none).
  virtual double regen_capacity_nm(double speed_radps) const = 0;
  /// Crank or rotor inertia [kg·m²].
  virtual double inertia_kgm2() const = 0;
  /// Lowest speed at which it runs connected to the driveline [rad/s] (an engine's idle, 0 for a motor).
  virtual double idle_speed_radps() const = 0;
  /// Time constant of the first-order lag of the torque behind the demand [s] (0: none).
  virtual double torque_lag_s() const = 0;
  /// Shaft torque at full demand [N·m].
  double max_torque_nm(double speed_radps) const { return shaft_torque_nm(speed_radps, 1.0); }
};

}  // namespace wb
