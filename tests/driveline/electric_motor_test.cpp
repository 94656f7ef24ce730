#include "driveline/electric_motor.hpp"

#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "core/units.hpp"
#include "driveline/driveline.hpp"

namespace wb {
namespace {

// 250 N·m up to 125 kW (the corner at 500 rad/s), regenerating 200 N·m up to 50 kW, 95 % efficient.
ElectricMotorParams motor() {
  ElectricMotorParams m;
  m.peak_torque_nm = 250.0;
  m.peak_power_w = 125e3;
  m.regen_peak_torque_nm = 200.0;
  m.regen_peak_power_w = 50e3;
  m.max_speed_radps = 1200.0;
  m.efficiency_speed_radps = {0.0, 1200.0};
  m.efficiency = {0.95, 0.95};
  m.inertia_kgm2 = 0.05;
  return m;
}

}  // namespace

TEST_CASE("the motor's envelope: constant torque, then constant power, nothing past top speed", "[motor]") {
  const ElectricMotor m(motor());
  CHECK(m.max_torque_nm(0.0) == 250.0);
  CHECK(m.max_torque_nm(400.0) == 250.0);
  CHECK(m.max_torque_nm(1000.0) == Approx(125.0).epsilon(1e-12));  // 125 kW / 1000 rad/s
  CHECK(m.max_torque_nm(1200.0) == 0.0);
  CHECK(m.shaft_torque_nm(1000.0, 0.4) == Approx(50.0).epsilon(1e-12));  // the pedal scales the envelope
  CHECK(m.idle_speed_radps() == 0.0);
}

TEST_CASE("regeneration within its torque and power", "[motor]") {
  const ElectricMotor m(motor());
  CHECK(m.regen_capacity_nm(100.0) == 200.0);
  CHECK(m.regen_capacity_nm(500.0) == Approx(100.0).epsilon(1e-12));  // 50 kW / 500 rad/s
  CHECK(m.regen_capacity_nm(1300.0) == 0.0);
}

TEST_CASE("the inverter reports the electromagnetic torque: shaft/η driving, shaft·η generating", "[motor]") {
  const ElectricMotor m(motor());
  CHECK(100.0 + m.internal_loss_torque_nm(300.0, 100.0) == Approx(100.0 / 0.95).epsilon(1e-12));
  CHECK(-100.0 + m.internal_loss_torque_nm(300.0, -100.0) == Approx(-95.0).epsilon(1e-12));
}

TEST_CASE("regeneration is none below its cut-off and full from its full speed", "[motor]") {
  DrivelineParams p;
  p.prime_mover = motor();
  p.final_drive_ratio = 9.7;
  p.regen = RegenParams{60.0, 5.0 * kKmhToMps, 8.0 * kKmhToMps};
  const Driveline d(p);
  CHECK(d.regen_share(0.0) == 0.0);
  CHECK(d.regen_share(5.0 * kKmhToMps) == 0.0);
  CHECK(d.regen_share(6.5 * kKmhToMps) == Approx(0.5).epsilon(1e-12));
  CHECK(d.regen_share(8.0 * kKmhToMps) == 1.0);
  CHECK(d.regen_share(50.0) == 1.0);
}

TEST_CASE("invalid motor parameters are named", "[motor]") {
  ElectricMotorParams m = motor();
  m.efficiency = {0.95};
  CHECK_THROWS_WITH(ElectricMotor(m), Catch::Contains("motor.efficiency has 1 entries; expected 2"));
  m = motor();
  m.peak_power_w = 0.0;
  CHECK_THROWS_WITH(ElectricMotor(m), Catch::Contains("motor.peak_power_w"));
}

}  // namespace wb
