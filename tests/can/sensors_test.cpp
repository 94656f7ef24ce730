#include "can/sensors.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "tests/can/bus_test_support.hpp"

namespace wb {
namespace {

constexpr double kReferenceTorqueNm = 2000.0;
constexpr std::uint64_t kSeed = 42;
// The ECUs' constants: wheel-based speed from a 0.5 m radius, vehicle speed from a 10:1 motor drive.
const SensorCalibration kCalibration{kReferenceTorqueNm, 0.5, 0.05};

// Every sensor the shipped catalogs use, measured by signal name.
class AllSensors {
 public:
  AllSensors(const SensorOptions& options, const SensorCalibration& calibration, std::uint64_t seed)
      : sensors_(signals(), options, calibration, seed) {}
  double measure(SignalName signal, const TruthSample& truth) { return sensors_.measure(signals().find(signal), truth); }
  static const SignalSet& signals() {
    static const SignalSet set = [] {
      SignalSet all;
      for (const std::string& name : catalog_names()) {
        const SignalSet& carried = message_catalog(name).signals();
        for (std::size_t i = 0; i < carried.size(); ++i) {
          // a calibration constant (SPN 544) is the bus's to send, not a sensor's to measure
          if (message_catalog(name).feeding({carried.name(i), carried.unit(i)})->from_calibration) continue;
          all.add({carried.name(i), carried.unit(i)});
        }
      }
      return all;
    }();
    return set;
  }

 private:
  Sensors sensors_;
};

TruthSample cruising_truth() {
  TruthSample truth;
  truth.t_s = 3.0;
  truth.speed_mps = 20.0;
  truth.wheel_speed_radps = 40.0;
  truth.specific_force_mps2 = 0.3;
  truth.engine_speed_radps = 150.0;
  truth.engine_torque_nm = 600.0;
  truth.engine_friction_torque_nm = 100.0;
  truth.accelerator_pedal = 0.45;
  truth.gear = 9;
  truth.brake_applied = true;
  truth.clutch_depressed = false;
  return truth;
}


TEST_CASE("sensor defaults", "[can][sensors]") {
  const SensorOptions options;
  CHECK(options.wheel_speed_sigma_mps == 0.02);
  CHECK(options.wheel_speed_bias_mps == 0.0);
  CHECK(options.engine_speed_sigma_radps == Approx(kPi / 30.0));
  CHECK(options.actual_torque_sigma == 0.01);
  CHECK(options.actual_torque_bias == 0.0);
  CHECK(options.accelerator_pedal_sigma == 0.0);
  CHECK_NOTHROW(options.validate());
}

TEST_CASE("zero noise measures the truth exactly", "[can][sensors]") {
  AllSensors sensors(test::noise_free(), kCalibration, kSeed);
  const TruthSample truth = cruising_truth();
  CHECK(sensors.measure(bus_signal::kWheelSpeed, truth) == 20.0);
  CHECK(sensors.measure(bus_signal::kEngineSpeed, truth) == 150.0);
  // indicated torque = (brake + friction) / reference = 700 / 2000
  CHECK(sensors.measure(bus_signal::kActualEngineTorque, truth) == 0.35);
  CHECK(sensors.measure(bus_signal::kNominalFrictionTorque, truth) == 0.05);
  CHECK(sensors.measure(bus_signal::kAcceleratorPedal, truth) == 0.45);
  CHECK(sensors.measure(bus_signal::kBrakeSwitch, truth) == 1.0);
  CHECK(sensors.measure(bus_signal::kClutchSwitch, truth) == 0.0);
  CHECK(sensors.measure(bus_signal::kCurrentGear, truth) == 9.0);
  CHECK(sensors.measure(bus_signal::kMotorTorque, truth) == 700.0);  // the inverter's electromagnetic torque
  CHECK(sensors.measure(bus_signal::kLongitudinalAccel, truth) == 0.3);
  CHECK(sensors.measure(bus_signal::kVehicleSpeed, truth) == Approx(150.0 * 0.05));
}

TEST_CASE("the wheel-based speed is what the wheels turn times the calibrated radius", "[can][sensors]") {
  // Slip or a true radius off the calibrated one shows: the vehicle moves at 20 m/s, the wheels
  // turn at 42 rad/s (2 % slip on 0.5 m, or a 0.476 m tyre), the ECU reports 21 m/s.
  AllSensors sensors(test::noise_free(), kCalibration, kSeed);
  TruthSample truth = cruising_truth();
  truth.wheel_speed_radps = 42.0;
  CHECK(sensors.measure(bus_signal::kWheelSpeed, truth) == Approx(21.0));
}

TEST_CASE("biases add to the truth", "[can][sensors]") {
  SensorOptions options = test::noise_free();
  options.wheel_speed_bias_mps = 0.1;
  options.actual_torque_bias = -0.02;
  AllSensors sensors(options, kCalibration, kSeed);
  CHECK(sensors.measure(bus_signal::kWheelSpeed, cruising_truth()) == Approx(20.1));
  CHECK(sensors.measure(bus_signal::kActualEngineTorque, cruising_truth()) == Approx(0.33));
}

// The sample std s of n normal draws has relative standard error ≈ 1/sqrt(2(n − 1)) (the
// chi distribution with n − 1 degrees of freedom), 0.5 % for n = 20000; the sample mean has
// standard error σ/sqrt(n). Both are tested at 5 standard errors (a false failure ~ 6e-7).
TEST_CASE("noise has the configured standard deviation", "[can][sensors]") {
  constexpr int kDraws = 20000;
  SensorOptions options;
  options.wheel_speed_sigma_mps = 0.05;
  options.engine_speed_sigma_radps = 2.0;
  options.actual_torque_sigma = 0.01;
  options.accelerator_pedal_sigma = 0.004;
  AllSensors sensors(options, kCalibration, kSeed);
  const TruthSample truth = cruising_truth();
  const struct {
    SignalName id;
    double truth;
    double sigma;
  } cases[] = {{bus_signal::kWheelSpeed, 20.0, 0.05},
               {bus_signal::kEngineSpeed, 150.0, 2.0},
               {bus_signal::kActualEngineTorque, 0.35, 0.01},
               {bus_signal::kAcceleratorPedal, 0.45, 0.004}};
  const double n = kDraws;
  for (const auto& c : cases) {
    INFO(c.id.name);
    double sum = 0.0;
    double sum_sq = 0.0;
    for (int i = 0; i < kDraws; ++i) {
      const double e = sensors.measure(c.id, truth) - c.truth;
      sum += e;
      sum_sq += e * e;
    }
    const double mean = sum / n;
    const double std = std::sqrt((sum_sq - n * mean * mean) / (n - 1.0));
    CHECK(std::abs(mean) < 5.0 * c.sigma / std::sqrt(n));
    CHECK(std::abs(std / c.sigma - 1.0) < 5.0 / std::sqrt(2.0 * (n - 1.0)));
  }
}

TEST_CASE("sensor noise is deterministic per seed and stream", "[can][sensors]") {
  AllSensors a(SensorOptions{}, kCalibration, kSeed);
  AllSensors b(SensorOptions{}, kCalibration, kSeed);
  AllSensors c(SensorOptions{}, kCalibration, kSeed + 1);
  const TruthSample truth = cruising_truth();
  const double first = a.measure(bus_signal::kWheelSpeed, truth);
  CHECK(first == b.measure(bus_signal::kWheelSpeed, truth));
  CHECK(first != c.measure(bus_signal::kWheelSpeed, truth));
  // Draws on one signal do not move another's stream.
  a.measure(bus_signal::kEngineSpeed, truth);
  CHECK(a.measure(bus_signal::kWheelSpeed, truth) == b.measure(bus_signal::kWheelSpeed, truth));
}

TEST_CASE("invalid sensor options throw naming the option, value and range", "[can][sensors]") {
  SensorOptions options;
  options.wheel_speed_sigma_mps = -1.0 * kKmhToMps;  // messages speak the file's key and unit
  CHECK_THROWS_WITH(options.validate(),
                    "sensors.wheel_speed_sigma_kmh = -1 is outside [0, 36]");
  options.wheel_speed_sigma_mps = 40.0 * kKmhToMps;
  CHECK_THROWS_WITH(options.validate(),
                    "sensors.wheel_speed_sigma_kmh = 40 is outside [0, 36]");
  options = SensorOptions{};
  options.actual_torque_bias = std::nan("");
  CHECK_THROWS_AS(options.validate(), InputError);
  CHECK_THROWS_WITH(AllSensors(SensorOptions{}, SensorCalibration{2000.0, 0.0, 0.0}, kSeed),
                    "calibration.wheel_radius_m = 0 is outside (0, 10]");
}

TEST_CASE("every sensor option's file range holds its default and its ends pass validate()", "[can][sensors]") {
  // One table serves the loader and validate(): a value the loader accepts cannot fail later.
  for (const SensorOptionField& f : sensor_option_fields()) {
    CAPTURE(f.key);
    const SensorOptions defaults;
    const double value = sensor_option_file_value(defaults, f);
    CHECK(value >= f.lo);
    CHECK(value <= f.hi);
    for (const double end : {f.lo, f.hi}) {
      SensorOptions o;
      o.*f.member = end * f.si_per_unit;
      CHECK_NOTHROW(o.validate());
    }
  }
}

}  // namespace
}  // namespace wb
