#include "can/sensors.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "core/parameter_check.hpp"
#include "core/error.hpp"

namespace wb {

namespace {

constexpr double kMaxReferenceTorqueNm = 100000.0;

std::string stream_name(SignalName signal) { return "sensor." + std::string(signal.name); }

// What each signal of the shipped catalogs measures, by its name.
const std::array<std::pair<SignalName, Sensors::Quantity>, 11>& quantities() {
  using Q = Sensors::Quantity;
  static constexpr std::array<std::pair<SignalName, Q>, 11> table = {{
      {bus_signal::kWheelSpeed, Q::kWheelSpeed},
      {bus_signal::kVehicleSpeed, Q::kVehicleSpeed},
      {bus_signal::kEngineSpeed, Q::kEngineSpeed},
      {bus_signal::kActualEngineTorque, Q::kActualEngineTorque},
      {bus_signal::kNominalFrictionTorque, Q::kNominalFrictionTorque},
      {bus_signal::kMotorTorque, Q::kMotorTorque},
      {bus_signal::kLongitudinalAccel, Q::kLongitudinalAccel},
      {bus_signal::kAcceleratorPedal, Q::kAcceleratorPedal},
      {bus_signal::kBrakeSwitch, Q::kBrakeSwitch},
      {bus_signal::kClutchSwitch, Q::kClutchSwitch},
      {bus_signal::kCurrentGear, Q::kCurrentGear},
  }};
  return table;
}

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

Sensors::Sensors(const SignalSet& signals, const SensorOptions& options, const SensorCalibration& calibration,
                 std::uint64_t run_seed)
    : options_(options),
      calibration_(calibration),
      wheel_speed_noise_(run_seed, stream_name(bus_signal::kWheelSpeed)),
      engine_speed_noise_(run_seed, stream_name(bus_signal::kEngineSpeed)),
      actual_torque_noise_(run_seed, stream_name(bus_signal::kActualEngineTorque)),
      accelerator_pedal_noise_(run_seed, stream_name(bus_signal::kAcceleratorPedal)),
      motor_torque_noise_(run_seed, stream_name(bus_signal::kMotorTorque)),
      accel_noise_(run_seed, stream_name(bus_signal::kLongitudinalAccel)) {
  options_.validate();
  calibration_.validate();
  for (std::size_t i = 0; i < signals.size(); ++i) {
    const auto& table = quantities();
    const auto it = std::find_if(table.begin(), table.end(), [&](const auto& q) { return q.first.name == signals.name(i); });
    WB_CHECK(it != table.end(), "no sensor measures signal '" + signals.name(i) + "'");
    quantity_.push_back(it->second);
  }
}

double Sensors::measure(std::size_t signal, const TruthSample& truth) {
  switch (quantity_[signal]) {
    case Quantity::kWheelSpeed:
      return truth.wheel_speed_radps * calibration_.wheel_radius_m + options_.wheel_speed_bias_mps +
             wheel_speed_noise_.normal(options_.wheel_speed_sigma_mps);
    case Quantity::kVehicleSpeed: return truth.engine_speed_radps * calibration_.speed_per_motor_speed;
    case Quantity::kEngineSpeed:
      return truth.engine_speed_radps + engine_speed_noise_.normal(options_.engine_speed_sigma_radps);
    case Quantity::kActualEngineTorque:
      return (truth.engine_torque_nm + truth.engine_friction_torque_nm) / calibration_.reference_torque_nm +
             options_.actual_torque_bias + actual_torque_noise_.normal(options_.actual_torque_sigma);
    case Quantity::kNominalFrictionTorque:
      return truth.engine_friction_torque_nm / calibration_.reference_torque_nm;
    case Quantity::kMotorTorque:
      return truth.engine_torque_nm + truth.engine_friction_torque_nm + motor_torque_noise_.normal(options_.motor_torque_sigma_nm);
    case Quantity::kLongitudinalAccel:
      return truth.specific_force_mps2 + accel_noise_.normal(options_.longitudinal_accel_sigma_mps2);
    case Quantity::kAcceleratorPedal:
      return truth.accelerator_pedal + accelerator_pedal_noise_.normal(options_.accelerator_pedal_sigma);
    case Quantity::kBrakeSwitch: return truth.brake_applied ? 1.0 : 0.0;
    case Quantity::kClutchSwitch: return truth.clutch_depressed ? 1.0 : 0.0;
    case Quantity::kCurrentGear: return static_cast<double>(truth.gear);
  }
  WB_CHECK(false, "sensor quantity out of range");
}

}  // namespace wb
