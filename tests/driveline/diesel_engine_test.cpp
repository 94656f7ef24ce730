#include "driveline/diesel_engine.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/units.hpp"
#include "tests/support/test_vehicle.hpp"

namespace wb {
namespace {

using Catch::Contains;

DieselEngineParams truck_engine() { return test::truck_engine(); }

double rpm(double value) { return value * kRpmToRadPerS; }

}  // namespace

TEST_CASE("the engine maps interpolate the tables", "[engine]") {
  const DieselEngine engine(truck_engine());
  // Hand calculation at 1100 rpm, halfway between the 1000 and 1200 rpm breakpoints:
  // full load (600 + 700)/2 = 650 N·m, friction (53 + 55)/2 = 54 N·m. Tolerance 1e-9 N·m.
  CHECK(engine.full_load_torque(rpm(1100.0)) == Approx(650.0).margin(1e-9));
  CHECK(engine.friction_torque(rpm(1100.0)) == Approx(54.0).margin(1e-9));
  CHECK(engine.full_load_torque(rpm(2000.0)) == Approx(700.0).margin(1e-9));
  // Past the last breakpoint the map holds its last value (0 N·m at full load: the governor).
  CHECK(engine.full_load_torque(rpm(3000.0)) == 0.0);
  CHECK(engine.friction_torque(rpm(3000.0)) == 77.0);
  CHECK(engine.full_load_torque(rpm(300.0)) == 350.0);
}

TEST_CASE("with the pedal up the net torque is minus the friction", "[engine]") {
  const DieselEngine engine(truck_engine());
  for (const double r : {600.0, 800.0, 1100.0, 2000.0, 2500.0, 2600.0}) {
    CAPTURE(r);
    CHECK(engine.shaft_torque_nm(rpm(r), 0.0) == -engine.friction_torque(rpm(r)));
  }
  CHECK(engine.shaft_torque_nm(rpm(1100.0), 0.0) == Approx(-54.0).margin(1e-9));
}

TEST_CASE("with the pedal down the net torque is the full-load torque", "[engine]") {
  const DieselEngine engine(truck_engine());
  for (const double r : {600.0, 800.0, 1100.0, 2000.0, 2500.0, 2600.0}) {
    CAPTURE(r);
    // p·(T_full + T_fric) − T_fric at p = 1: exact up to one rounding, 1e-9 N·m.
    CHECK(engine.shaft_torque_nm(rpm(r), 1.0) == Approx(engine.full_load_torque(rpm(r))).margin(1e-9));
  }
}

TEST_CASE("the net torque is linear in the pedal", "[engine]") {
  const DieselEngine engine(truck_engine());
  const double w = rpm(1100.0);
  // Hand calculation at 1100 rpm, p = 0.5: 0.5·(650 + 54.0) − 54.0 = 298 N·m.
  CHECK(engine.shaft_torque_nm(w, 0.5) == Approx(298).margin(1e-9));
  const double up = engine.shaft_torque_nm(w, 0.0);
  const double down = engine.shaft_torque_nm(w, 1.0);
  for (const double p : {0.1, 0.25, 0.5, 0.8, 0.95}) {
    CAPTURE(p);
    CHECK(engine.shaft_torque_nm(w, p) == Approx(up + p * (down - up)).margin(1e-9));
  }
}

TEST_CASE("the idle governor fuels fully at idle and not at idle + band", "[engine]") {
  // Δω_gov = 50 rpm: at 600 rpm full fuel with the pedal up, at 625 rpm half, from 650 rpm none.
  DieselEngineParams p = truck_engine();
  p.governor_band_radps = rpm(50.0);
  const DieselEngine engine(p);
  CHECK(engine.shaft_torque_nm(rpm(600.0), 0.0) == Approx(350.0).margin(1e-9));
  CHECK(engine.shaft_torque_nm(rpm(625.0), 0.0) == Approx(0.5 * (350.0 + 25.0 / 200.0 * 100.0 + 49.0 + 25.0 / 200.0 * 2.0) -
                                                         (49.0 + 25.0 / 200.0 * 2.0)).margin(1e-9));
  CHECK(engine.shaft_torque_nm(rpm(650.0), 0.0) == Approx(-engine.friction_torque(rpm(650.0))).margin(1e-9));
  CHECK(engine.shaft_torque_nm(rpm(625.0), 0.8) > engine.shaft_torque_nm(rpm(625.0), 0.0));  // the pedal above the governor
  CHECK(engine.internal_loss_torque_nm(rpm(1100.0), 123.0) == Approx(54.0).margin(1e-9));  // SPN 513 adds the friction
}

TEST_CASE("valid engine parameters are kept", "[engine]") {
  const DieselEngineParams p = truck_engine();
  REQUIRE_NOTHROW(p.validate());
  const DieselEngine engine(p);
  CHECK(engine.params().idle_speed_radps == p.idle_speed_radps);
  CHECK(engine.params().inertia_kgm2 == 1.35);
}

TEST_CASE("invalid engine parameters throw InputError naming the parameter", "[engine]") {
  DieselEngineParams p = truck_engine();
  SECTION("default parameters (empty maps)") {
    CHECK_THROWS_WITH(DieselEngine(DieselEngineParams{}), Contains("engine.speed_radps"));
  }
  SECTION("NaN inertia") {
    p.inertia_kgm2 = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(DieselEngine(p), InputError);
    CHECK_THROWS_WITH(DieselEngine(p), Contains("engine.inertia_kgm2") && Contains("nan"));
  }
  SECTION("friction table shorter than the speed table") {
    p.friction_torque_nm.pop_back();
    CHECK_THROWS_AS(DieselEngine(p), InputError);
    CHECK_THROWS_WITH(DieselEngine(p), Contains("engine.friction_torque_nm") && Contains("7 entries") &&
                                     Contains("expected 8"));
  }
  SECTION("full-load table shorter than the speed table") {
    p.full_load_torque_nm.pop_back();
    CHECK_THROWS_AS(DieselEngine(p), InputError);
  }
  SECTION("speed breakpoints not increasing") {
    p.speed_radps[2] = p.speed_radps[1];
    CHECK_THROWS_WITH(DieselEngine(p), Contains("engine.speed_radps[2]"));
  }
  SECTION("negative full-load torque") {
    p.full_load_torque_nm[1] = -1.0;
    CHECK_THROWS_WITH(DieselEngine(p), Contains("engine.full_load_torque_nm[1] = -1"));
  }
  SECTION("idle outside the map") {
    p.idle_speed_radps = rpm(500.0);
    CHECK_THROWS_WITH(DieselEngine(p), Contains("engine.idle_speed_radps"));
  }
  SECTION("reference torque too small") {
    p.reference_torque_nm = 0.0;
    CHECK_THROWS_WITH(DieselEngine(p), Contains("engine.reference_torque_nm = 0"));
  }
  SECTION("a reference torque so low that SPN 513 would saturate") {
    // Peak indicated torque of the map: 700 + 67 = 767 N·m at 2000 rpm; 125 % of 600 N·m is 750.
    p.reference_torque_nm = 600.0;
    CHECK_THROWS_WITH(DieselEngine(p), Contains("engine.reference_torque_nm = 600 N·m") && Contains("767 N·m") &&
                                     Contains("give at least 613.6 N·m"));
    p.reference_torque_nm = 613.6;
    CHECK_NOTHROW(DieselEngine(p));
  }
  SECTION("no full-load torque at idle") {
    p.full_load_torque_nm.assign(p.full_load_torque_nm.size(), 0.0);
    CHECK_THROWS_WITH(DieselEngine(p), Contains("engine.full_load_torque_nm is 0 at the idle speed (600 rpm)"));
  }
}

// A full-load table shorter than the speed table is blamed on itself, not on the speeds.
TEST_CASE("a short full-load table is named in the message", "[engine]") {
  DieselEngineParams p = truck_engine();
  p.full_load_torque_nm.pop_back();
  CHECK_THROWS_WITH(DieselEngine(p), Contains("engine.full_load_torque_nm"));
}

}  // namespace wb
