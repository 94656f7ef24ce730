#pragma once
/// @file
/// The vehicle's sensors as the ECUs see them: each turns the truth into the measured SI value of
/// one bus signal, with Gaussian noise and a constant bias (quantisation and range limits are the
/// codec's, applied when the value is encoded).
///
/// Inputs: a TruthSample (SI). Output: the measured value of a SignalId, in SI (fractions for
/// J1939 percentages). Parameters: SensorOptions and the engine reference torque (SPN 544) [N·m].
/// Measurements:
/// - wheel speed = speed_mps + bias + N(0, σ²)
/// - engine speed = engine_speed_radps + N(0, σ²)
/// - actual torque = (engine_torque_nm + engine_friction_torque_nm) / T_ref + bias + N(0, σ²):
///   J1939 "actual engine % torque" (SPN 513) is indicated torque, friction included
///   ([J1939-71])
/// - nominal friction = engine_friction_torque_nm / T_ref (SPN 514)
/// - pedal = accelerator_pedal + N(0, σ²); switches 0/1; gear as an integer.
/// Each noisy signal has its own random stream "sensor.<signal_name>", one draw per measurement.

#include <array>
#include <cstdint>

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
const std::array<SensorOptionField, 6>& sensor_option_fields();
/// The file value of a field: the shortest decimal that converts back exactly (core/units.hpp).
double sensor_option_file_value(const SensorOptions& options, const SensorOptionField& field);

/// Samples the truth into measured signal values.
class Sensors {
 public:
  /// Validates options and reference_torque_nm (in (0, 100000] N·m); streams from run_seed.
  Sensors(const SensorOptions& options, double reference_torque_nm, std::uint64_t run_seed);

  /// The measured SI value of signal id at the truth; draws fresh noise for noisy signals.
  double measure(SignalId id, const TruthSample& truth);

  /// The options in use.
  const SensorOptions& options() const { return options_; }
  /// Engine reference torque [N·m].
  double reference_torque_nm() const { return reference_torque_nm_; }

 private:
  SensorOptions options_;
  double reference_torque_nm_;
  RandomStream wheel_speed_noise_;
  RandomStream engine_speed_noise_;
  RandomStream actual_torque_noise_;
  RandomStream accelerator_pedal_noise_;
};

}  // namespace wb
