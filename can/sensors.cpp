#include "can/sensors.hpp"

#include <string>

#include "core/parameter_check.hpp"
#include "core/error.hpp"

namespace wb {

namespace {

constexpr double kMaxReferenceTorqueNm = 100000.0;

std::string stream_name(SignalId id) { return "sensor." + std::string(signal_name(id)); }

}  // namespace

const std::array<SensorOptionField, 8>& sensor_option_fields() {
  static const std::array<SensorOptionField, 8> fields = {{
      {"wheel_speed_sigma_kmh", &SensorOptions::wheel_speed_sigma_mps, kKmhToMps, 0.0, 36.0, "km/h"},
      {"wheel_speed_bias_kmh", &SensorOptions::wheel_speed_bias_mps, kKmhToMps, -36.0, 36.0, "km/h"},
      {"engine_speed_sigma_rpm", &SensorOptions::engine_speed_sigma_radps, kRpmToRadPerS, 0.0, 1000.0, "rpm"},
      {"actual_torque_sigma_pct", &SensorOptions::actual_torque_sigma, kPercent, 0.0, 50.0, "%"},
      {"actual_torque_bias_pct", &SensorOptions::actual_torque_bias, kPercent, -50.0, 50.0, "%"},
      {"accelerator_pedal_sigma_pct", &SensorOptions::accelerator_pedal_sigma, kPercent, 0.0, 50.0, "%"},
      {"motor_torque_sigma_nm", &SensorOptions::motor_torque_sigma_nm, 1.0, 0.0, 1000.0, "N·m"},
      {"longitudinal_accel_sigma_mps2", &SensorOptions::longitudinal_accel_sigma_mps2, 1.0, 0.0, 10.0, "m/s²"},
  }};
  return fields;
}

double sensor_option_file_value(const SensorOptions& options, const SensorOptionField& field) {
  return exact_in_units(options.*field.member, field.si_per_unit);
}

void SensorOptions::validate() const {
  for (const SensorOptionField& f : sensor_option_fields()) {
    require_in(std::string("sensors.") + f.key, sensor_option_file_value(*this, f), Interval::closed(f.lo, f.hi));
  }
}

void SensorCalibration::validate() const {
  require_in("reference_torque_nm", reference_torque_nm, Interval::closed(0.0, kMaxReferenceTorqueNm));
  require_in("calibration.wheel_radius_m", wheel_radius_m, Interval::open_closed(0.0, 10.0));
  require_in("calibration.speed_per_motor_speed", speed_per_motor_speed, Interval::closed(0.0, 10.0));
}

Sensors::Sensors(const SensorOptions& options, const SensorCalibration& calibration, std::uint64_t run_seed)
    : options_(options),
      calibration_(calibration),
      wheel_speed_noise_(run_seed, stream_name(SignalId::kWheelSpeed)),
      engine_speed_noise_(run_seed, stream_name(SignalId::kEngineSpeed)),
      actual_torque_noise_(run_seed, stream_name(SignalId::kActualEngineTorque)),
      accelerator_pedal_noise_(run_seed, stream_name(SignalId::kAcceleratorPedal)),
      motor_torque_noise_(run_seed, stream_name(SignalId::kMotorTorque)),
      accel_noise_(run_seed, stream_name(SignalId::kLongitudinalAccel)) {
  options_.validate();
  calibration_.validate();
}

double Sensors::measure(SignalId id, const TruthSample& truth) {
  switch (id) {
    case SignalId::kWheelSpeed:
      return truth.wheel_speed_radps * calibration_.wheel_radius_m + options_.wheel_speed_bias_mps +
             wheel_speed_noise_.normal(options_.wheel_speed_sigma_mps);
    case SignalId::kVehicleSpeed: return truth.engine_speed_radps * calibration_.speed_per_motor_speed;
    case SignalId::kEngineSpeed:
      return truth.engine_speed_radps + engine_speed_noise_.normal(options_.engine_speed_sigma_radps);
    case SignalId::kActualEngineTorque:
      return (truth.engine_torque_nm + truth.engine_friction_torque_nm) / calibration_.reference_torque_nm +
             options_.actual_torque_bias + actual_torque_noise_.normal(options_.actual_torque_sigma);
    case SignalId::kNominalFrictionTorque:
      return truth.engine_friction_torque_nm / calibration_.reference_torque_nm;
    case SignalId::kMotorTorque:
      return truth.engine_torque_nm + truth.engine_friction_torque_nm + motor_torque_noise_.normal(options_.motor_torque_sigma_nm);
    case SignalId::kLongitudinalAccel:
      return truth.specific_force_mps2 + accel_noise_.normal(options_.longitudinal_accel_sigma_mps2);
    case SignalId::kAcceleratorPedal:
      return truth.accelerator_pedal + accelerator_pedal_noise_.normal(options_.accelerator_pedal_sigma);
    case SignalId::kBrakeSwitch: return truth.brake_applied ? 1.0 : 0.0;
    case SignalId::kClutchSwitch: return truth.clutch_depressed ? 1.0 : 0.0;
    case SignalId::kCurrentGear: return static_cast<double>(truth.gear);
    case SignalId::kCount: break;
  }
  WB_CHECK(false, "signal id out of range");
}

}  // namespace wb
