#pragma once
/// @file
/// The vehicle's sensors as the ECUs see them: each turns the truth into the measured SI value of
/// one bus signal, with Gaussian noise and a constant bias (quantisation and range limits are the
/// codec's, applied when the value is encoded).
///
/// Inputs: a TruthSample (SI). Output: the measured value of a catalog signal, in SI (fractions for
/// J1939 percentages). Parameters: SensorOptions and the ECUs' calibration: the engine reference
/// torque (SPN 544) [N·m], the wheel radius and the motor-speed factor they compute speeds with.
/// Measurements:
/// - wheel-based speed = wheel_speed_radps·r_cal + bias + N(0, σ²): the ECU counts wheel turns and
///   multiplies by the radius it was calibrated with, so tyre slip and a true radius off the
///   calibrated one show in it
/// - vehicle speed (from the motor) = engine_speed_radps·(v per ω)_cal
/// - engine speed = engine_speed_radps + N(0, σ²)
/// - actual torque = (engine_torque_nm + engine_friction_torque_nm) / T_ref + bias + N(0, σ²):
///   J1939 "actual engine % torque" (SPN 513) is indicated torque, friction included ([J1939-71])
/// - nominal friction = engine_friction_torque_nm / T_ref (SPN 514)
/// - motor torque = engine_torque_nm + engine_friction_torque_nm + N(0, σ²): the inverter's
///   electromagnetic torque
/// - longitudinal acceleration = specific_force_mps2 + N(0, σ²)
/// - pedal = accelerator_pedal + N(0, σ²); switches 0/1; gear as an integer.
/// Each noisy signal has its own random stream "sensor.<signal_name>", one draw per measurement.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/random_stream.hpp"
#include "core/signal_snapshot.hpp"
#include "core/truth_sample.hpp"
#include "core/units.hpp"

namespace wb {

/// Noise and bias of the analog sensors, SI. Ranges: sensor_option_fields().
struct SensorOptions {
  double wheel_speed_sigma_mps = 0.02;  ///< wheel speed noise std [m/s]
  double wheel_speed_bias_mps = 0.0;    ///< wheel speed constant bias [m/s]
  double engine_speed_sigma_radps = 1.0 * kRpmToRadPerS;  ///< engine speed noise std [rad/s] (1 rpm)
  double actual_torque_sigma = 0.01;    ///< actual torque noise std [fraction of reference]
  double actual_torque_bias = 0.0;      ///< actual torque bias [fraction of reference]
  double accelerator_pedal_sigma = 0.0; ///< pedal noise std [fraction]
  double motor_torque_sigma_nm = 1.0;   ///< inverter motor torque noise std [N·m]
  double longitudinal_accel_sigma_mps2 = 0.02;  ///< accelerometer noise std [m/s²]

  /// Throws InputError naming the first option outside its range, in the file's key and unit
  /// ("sensors.wheel_speed_sigma_kmh = 40 is outside [0, 36]").
  void validate() const;
};

/// One SensorOptions member as a scenario file names it: the one place its key, unit and range are
/// written, read by the loader, the writer of resolved scenarios and validate() alike.
struct SensorOptionField {
  const char* key;                 ///< key in [sensors], with its unit suffix
  double SensorOptions::*member;   ///< the SI member
  double si_per_unit;              ///< SI value = file value × si_per_unit
  double lo;                       ///< smallest accepted file value (inclusive)
  double hi;                       ///< largest accepted file value (inclusive)
  const char* unit;                ///< unit of the file value, for messages
};

/// Every SensorOptions member, in file order.
const std::array<SensorOptionField, 8>& sensor_option_fields();
/// The file value of a field: the shortest decimal that converts back exactly (core/units.hpp).
double sensor_option_file_value(const SensorOptions& options, const SensorOptionField& field);

/// What the vehicle's ECUs were calibrated with: the constants they turn their raw readings into
/// signals with (the nominal vehicle's, not the truth's).
struct SensorCalibration {
  double reference_torque_nm = 0.0;     ///< J1939 SPN 544 [N·m] (0: no percent torque signals)
  double wheel_radius_m = 0.0;          ///< radius the wheel-based speed is computed with [m] > 0
  double speed_per_motor_speed = 0.0;   ///< vehicle speed per motor speed, r/(i_g·i_0) [m/rad] (0: none)
  /// Throws InputError naming the first value outside its domain.
  void validate() const;
};

/// Samples the truth into measured signal values.
class Sensors {
 public:
  /// What a sensor measures.
  enum class Quantity {
    kWheelSpeed, kVehicleSpeed, kEngineSpeed, kActualEngineTorque, kNominalFrictionTorque, kMotorTorque,
    kLongitudinalAccel, kAcceleratorPedal, kBrakeSwitch, kClutchSwitch, kCurrentGear,
  };

  /// Sensors for every signal of `signals` (an InternalError names one no sensor measures);
  /// validates options and calibration; streams from run_seed.
  Sensors(const SignalSet& signals, const SensorOptions& options, const SensorCalibration& calibration,
          std::uint64_t run_seed);

  /// The measured SI value of signal i of the set at the truth; draws fresh noise for noisy signals.
  double measure(std::size_t signal, const TruthSample& truth);

  /// The options in use.
  const SensorOptions& options() const { return options_; }
  /// The calibration in use.
  const SensorCalibration& calibration() const { return calibration_; }

 private:
  SensorOptions options_;
  SensorCalibration calibration_;
  std::vector<Quantity> quantity_;  // per signal of the set
  RandomStream wheel_speed_noise_;
  RandomStream engine_speed_noise_;
  RandomStream actual_torque_noise_;
  RandomStream accelerator_pedal_noise_;
  RandomStream motor_torque_noise_;
  RandomStream accel_noise_;
};

}  // namespace wb
