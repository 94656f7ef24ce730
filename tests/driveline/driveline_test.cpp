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
  p.accessories.base_torque_nm = 20.0;
  return p;
}

// Hand-calculation constants of the truck (test_vehicle.hpp): i_0 = 5.43, η_0 = 0.95.
constexpr double kR3 = 2.13 * 5.43;      // R in 3rd = 11.5659
constexpr double kEta3 = 0.96 * 0.95;    // η in 3rd = 0.912

}  // namespace

TEST_CASE("overall ratio and efficiency combine gearbox and final drive", "[driveline]") {
  const Driveline d(truck_driveline());
  CHECK(d.overall_ratio(3) == Approx(11.5659).epsilon(1e-12));
  CHECK(d.efficiency(3) == Approx(0.912).epsilon(1e-12));
  CHECK(d.overall_ratio(6) == Approx(0.78 * 5.43).epsilon(1e-12));
  CHECK(d.efficiency(5) == Approx(0.98 * 0.95).epsilon(1e-12));
  CHECK_THROWS_AS(d.overall_ratio(0), InternalError);
}

TEST_CASE("driving, the losses take from the flow: T_w = T_in·R·η; the wheels driving, T_w = T_in·R/η", "[driveline]") {
  const Driveline d(truck_driveline());
  // T_in = 278 N·m in 3rd: 278·11.5659·0.912 = 2932.372 N·m; −74 N·m (engine braking): −74·11.5659/0.912 = −938.461 N·m.
  CHECK(d.wheel_torque_nm(278.0, 3) == Approx(2932.3720224).epsilon(1e-9));
  CHECK(d.wheel_torque_nm(-74.0, 3) == Approx(-938.46118421).epsilon(1e-9));
  CHECK(d.wheel_torque_nm(0.0, 3) == 0.0);
  // input_torque_nm is its inverse on both sides of 0.
  for (const double t : {-500.0, -1.0, 1.0, 278.0, 700.0}) {
    CAPTURE(t);
    CHECK(d.input_torque_nm(d.wheel_torque_nm(t, 3), 3) == Approx(t).epsilon(1e-12));
  }
  CHECK(d.wheel_torque_nm(1.0, 3) / d.wheel_torque_nm(-1.0, 3) == Approx(-kEta3 * kEta3).epsilon(1e-12));
  (void)kR3;
}

TEST_CASE("a retarder's torque rises with the square of its speed up to its limit", "[driveline]") {
  DrivelineParams p = truck_driveline();
  p.retarder = RetarderParams{3000.0, 1500.0 * kRpmToRadPerS};
  const Driveline d(p);
  const double full = 1500.0 * kRpmToRadPerS / 5.43;  // wheel speed at which the output turns at 1500 rpm
  // At the wheels ×i_0/η_0: 3000·5.43/0.95 = 17147.37 N·m; at half the speed a quarter of it.
  CHECK(d.retarder_capacity_nm(full) == Approx(3000.0 * 5.43 / 0.95).epsilon(1e-12));
  CHECK(d.retarder_capacity_nm(2.0 * full) == Approx(3000.0 * 5.43 / 0.95).epsilon(1e-12));
  CHECK(d.retarder_capacity_nm(0.5 * full) == Approx(0.25 * 3000.0 * 5.43 / 0.95).epsilon(1e-12));
  CHECK(d.retarder_capacity_nm(0.0) == 0.0);
  CHECK(Driveline(truck_driveline()).retarder_capacity_nm(full) == 0.0);  // none fitted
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
    p.accessories.base_torque_nm = -5.0;
    CHECK_THROWS_WITH(Driveline(p), Contains("accessories.torque_nm = -5"));
  }
  SECTION("an accessory torque the engine cannot carry at idle") {
    p.accessories.base_torque_nm = 300.0;
    p.accessories.compressor = AccessoryCycle{50.0, 60.0, 20.0, 0.0};  // 350 at once: the full-load torque at 600 rpm
    CHECK_THROWS_WITH(Driveline(p), Contains("the accessories take up to 350 N·m at once, not below the full-load torque at idle (350 N·m)"));
    p.accessories.base_torque_nm = 299.0;
    CHECK_NOTHROW(Driveline(p));
  }
  SECTION("a clutch whose launch speed the engine cannot pull at") {
    p.clutch->launch_speed_radps = 2650.0 * kRpmToRadPerS;  // past the governor's cut-off at 2600 rpm
    CHECK_THROWS_WITH(Driveline(p), Contains("clutch.launch_speed_rpm = 2650 rpm is where the engine gives no full-load torque"));
  }
  SECTION("an invalid engine") {
    std::get<DieselEngineParams>(p.prime_mover).inertia_kgm2 = -1.0;
    CHECK_THROWS_WITH(Driveline(p), Contains("engine.inertia_kgm2"));
  }
  SECTION("an invalid gearbox") {
    p.gearbox.shift_time_s = 11.0;
    CHECK_THROWS_WITH(Driveline(p), Contains("gearbox.shift_time_s"));
  }
  SECTION("regeneration with an engine") {
    p.regen = RegenParams{50.0, 5.0 * kKmhToMps, 8.0 * kKmhToMps};
    CHECK_THROWS_WITH(Driveline(p), Contains("regenerative braking needs an electric motor"));
  }
}

}  // namespace wb
