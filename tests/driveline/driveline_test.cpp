#include "driveline/driveline.hpp"

#include <catch2/catch.hpp>
#include <limits>

#include "core/error.hpp"
#include "core/units.hpp"
#include "tests/support/test_vehicle.hpp"

namespace wb {
namespace {

using Catch::Contains;

/// The truck's driveline with 20 N·m of accessories, so that T_acc shows in every formula.
DrivelineParams truck_driveline() {
  DrivelineParams p = test::truck_params().driveline;
  p.accessory_torque_nm = 20.0;
  return p;
}

// Hand-calculation constants of the truck (test_vehicle.hpp): i_0 = 5.43, η_0 = 0.95.
constexpr double kR3 = 2.13 * 5.43;      // R in 3rd = 11.5659
constexpr double kEta3 = 0.96 * 0.95;    // η in 3rd = 0.912
constexpr double kR1 = 6.75 * 5.43;      // R in 1st = 36.6525
constexpr double kEta1 = 0.96 * 0.95;    // η in 1st
constexpr double kR4 = 1.39 * 5.43;      // R in 4th = 7.5477

}  // namespace

TEST_CASE("overall ratio and efficiency combine gearbox and final drive", "[driveline]") {
  const Driveline d(truck_driveline());
  CHECK(d.overall_ratio(3) == Approx(11.5659).epsilon(1e-12));
  CHECK(d.efficiency(3) == Approx(0.912).epsilon(1e-12));
  CHECK(d.overall_ratio(6) == Approx(0.78 * 5.43).epsilon(1e-12));
  CHECK(d.efficiency(5) == Approx(0.98 * 0.95).epsilon(1e-12));
  CHECK_THROWS_AS(d.overall_ratio(0), InternalError);
}

TEST_CASE("locked clutch, driving: ω_e = R·ω_w and T_w = (T_net − T_acc)·R·η", "[driveline]") {
  const Driveline d(truck_driveline());
  // Wheel speed chosen so the engine runs at 1100 rpm, where T_full = 650 and T_fric = 54.0 N·m.
  const double engine_speed = 1100.0 * kRpmToRadPerS;  // 115.19 rad/s
  const double wheel_speed = engine_speed / kR3;       // 9.960 rad/s
  const DrivelineOutput out = d.evaluate(ClutchState::kLocked, 3, wheel_speed, /* pedal = */ 0.5);
  // T_net = 0.5·(650 + 54.0) − 54.0 = 298 N·m; T_w = (298 − 20)·11.5659·0.912 = 2932.372 N·m.
  // Tolerance 1e-9 relative: the only error is floating-point rounding.
  CHECK(out.engine_speed_radps == Approx(engine_speed).epsilon(1e-12));
  CHECK(out.engine_torque_nm == Approx(298).epsilon(1e-9));
  CHECK(out.wheel_torque_nm == Approx(2932.3720224).epsilon(1e-9));
  CHECK(out.wheel_torque_nm == Approx((298 - 20.0) * kR3 * kEta3).epsilon(1e-9));
  // J_d = (J_e + J_gb)·R² = (1.35 + 0.15)·11.5659² = 200.655 kg·m².
  CHECK(out.reflected_inertia_kgm2 == Approx(200.655064215).epsilon(1e-9));
}

TEST_CASE("locked clutch, motoring: the losses divide, T_w = (T_net − T_acc)·R/η", "[driveline]") {
  const Driveline d(truck_driveline());
  const double wheel_speed = 1100.0 * kRpmToRadPerS / kR3;
  const DrivelineOutput out = d.evaluate(ClutchState::kLocked, 3, wheel_speed, /* pedal = */ 0.0);
  // T_net = −54.0 N·m; T_w = (−54.0 − 20)·11.5659/0.912 = −938.461 N·m (the wheels drive the engine,
  // so the gear losses add to the drag).
  CHECK(out.engine_torque_nm == Approx(-54.0).epsilon(1e-12));
  CHECK(out.wheel_torque_nm == Approx(-938.46118421).epsilon(1e-9));
  CHECK(out.wheel_torque_nm == Approx((-54.0 - 20.0) * kR3 / kEta3).epsilon(1e-9));
  CHECK(out.reflected_inertia_kgm2 == Approx(1.5 * kR3 * kR3).epsilon(1e-12));
}

TEST_CASE("locked clutch, the sign of the input torque picks η or 1/η", "[driveline]") {
  const Driveline d(truck_driveline());
  const double wheel_speed = 1100.0 * kRpmToRadPerS / kR3;
  // The engine torque just covers the accessories at p* = (20 + 54.0)/(650 + 54.0) = 0.101925...:
  // below it the wheel torque is negative, above it positive, and it is continuous through 0.
  const double p_zero = (20.0 + 54.0) / (650.0 + 54.0);
  CHECK(d.evaluate(ClutchState::kLocked, 3, wheel_speed, p_zero).wheel_torque_nm == Approx(0.0).margin(1e-9));
  CHECK(d.evaluate(ClutchState::kLocked, 3, wheel_speed, p_zero - 0.01).wheel_torque_nm ==
        Approx(-0.01 * 704.0 * kR3 / kEta3).epsilon(1e-6));
  CHECK(d.evaluate(ClutchState::kLocked, 3, wheel_speed, p_zero + 0.01).wheel_torque_nm ==
        Approx(0.01 * 704.0 * kR3 * kEta3).epsilon(1e-6));
}

TEST_CASE("slipping clutch: the engine holds launch speed and never pulls backwards", "[driveline]") {
  const Driveline d(truck_driveline());
  for (const double wheel_speed : {0.0, 0.5, 2.0}) {
    CAPTURE(wheel_speed);
    const DrivelineOutput out = d.evaluate(ClutchState::kSlipping, 1, wheel_speed, /* pedal = */ 0.5);
    // At launch (1000 rpm): T_full = 600, T_fric = 53 → T_net = 0.5·653 − 53 = 273.5 N·m,
    // T_w = (273.5 − 20)·36.6525·0.912 = 8473.765 N·m; J_d = J_gb·R² = 0.15·36.6525² (the engine turns
    // at its own speed, so its inertia does not move with the wheels).
    CHECK(out.engine_speed_radps == Approx(1000.0 * kRpmToRadPerS).epsilon(1e-12));
    CHECK(out.engine_torque_nm == Approx(273.5).epsilon(1e-12));
    CHECK(out.wheel_torque_nm == Approx(253.5 * kR1 * kEta1).epsilon(1e-9));
    CHECK(out.wheel_torque_nm == Approx(8473.76478).epsilon(1e-9));
    CHECK(out.reflected_inertia_kgm2 == Approx(0.15 * kR1 * kR1).epsilon(1e-12));
  }
  for (const double pedal : {0.0, 0.05, 0.1}) {  // T_net − T_acc < 0 for p < 73/653
    CAPTURE(pedal);
    const DrivelineOutput out = d.evaluate(ClutchState::kSlipping, 1, 0.3, pedal);
    CHECK(out.wheel_torque_nm == 0.0);
    CHECK(out.engine_torque_nm == Approx(pedal * 653.0 - 53.0).margin(1e-9));
  }
}

TEST_CASE("open clutch: no torque, no inertia, the engine idles", "[driveline]") {
  const Driveline d(truck_driveline());
  const double idle = 600.0 * kRpmToRadPerS;
  for (const double pedal : {0.0, 1.0}) {
    CAPTURE(pedal);
    const DrivelineOutput open = d.evaluate(ClutchState::kOpen, 3, 10.0, pedal);
    CHECK(open.wheel_torque_nm == 0.0);
    CHECK(open.reflected_inertia_kgm2 == 0.0);
    CHECK(open.engine_speed_radps == Approx(idle).epsilon(1e-12));
    CHECK(open.engine_torque_nm == 20.0);  // the idle governor covers the accessories
    // Neutral with the clutch up is the same as an open clutch.
    const DrivelineOutput neutral = d.evaluate(ClutchState::kLocked, 0, 10.0, pedal);
    CHECK(neutral.wheel_torque_nm == 0.0);
    CHECK(neutral.reflected_inertia_kgm2 == 0.0);
    CHECK(neutral.engine_speed_radps == Approx(idle).epsilon(1e-12));
  }
}

TEST_CASE("open during a shift: the engine runs at the target gear's synchronous speed", "[driveline]") {
  Driveline d(truck_driveline());
  d.gearbox().request(4, /* t_s = */ 0.0);
  REQUIRE(d.gearbox().shifting());
  // ω_w = 20 rad/s → synchronous speed in 4th 20·7.5477 = 150.954 rad/s (1441 rpm), above idle.
  const DrivelineOutput fast = d.evaluate(ClutchState::kLocked, d.gearbox().engaged(), 20.0, 0.3);
  CHECK(fast.engine_speed_radps == Approx(20.0 * kR4).epsilon(1e-12));
  CHECK(fast.wheel_torque_nm == 0.0);
  CHECK(fast.reflected_inertia_kgm2 == 0.0);
  // Slowly, the synchronous speed 2·7.5477 = 15.1 rad/s is below idle: the engine idles.
  const DrivelineOutput slow = d.evaluate(ClutchState::kOpen, 0, 2.0, 0.3);
  CHECK(slow.engine_speed_radps == Approx(600.0 * kRpmToRadPerS).epsilon(1e-12));
  // Once the shift is over, neutral-with-clutch-open idles again whatever the wheel speed.
  d.gearbox().update(10.0);
  CHECK(d.evaluate(ClutchState::kOpen, 4, 20.0, 0.3).engine_speed_radps ==
        Approx(600.0 * kRpmToRadPerS).epsilon(1e-12));
}

TEST_CASE("invalid driveline parameters throw InputError naming the parameter", "[driveline]") {
  DrivelineParams p = truck_driveline();
  SECTION("NaN final drive ratio") {
    p.final_drive_ratio = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(Driveline(p), InputError);
    CHECK_THROWS_WITH(Driveline(p), Contains("final_drive.ratio"));
  }
  SECTION("final drive efficiency above 1") {
    p.final_drive_efficiency = 1.1;
    CHECK_THROWS_WITH(Driveline(p), Contains("final_drive.efficiency = 1.1"));
  }
  SECTION("negative accessory torque") {
    p.accessory_torque_nm = -5.0;
    CHECK_THROWS_WITH(Driveline(p), Contains("accessory_torque_nm = -5"));
  }
  SECTION("an accessory torque the engine cannot carry at idle") {
    p.accessory_torque_nm = 350.0;  // the full-load torque at 600 rpm
    CHECK_THROWS_WITH(Driveline(p), Contains("accessory_torque_nm = 350 N·m is not below the full-load torque at idle (350 N·m)"));
    p.accessory_torque_nm = 349.0;
    CHECK_NOTHROW(Driveline(p));
  }
  SECTION("an invalid engine") {
    p.engine.inertia_kgm2 = -1.0;
    CHECK_THROWS_WITH(Driveline(p), Contains("engine.inertia_kgm2"));
  }
  SECTION("an invalid gearbox") {
    p.gearbox.shift_time_s = 11.0;
    CHECK_THROWS_WITH(Driveline(p), Contains("gearbox.shift_time_s"));
  }
}

}  // namespace wb
