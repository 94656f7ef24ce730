#include "driveline/gearbox.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "tests/support/test_vehicle.hpp"

namespace wb {
namespace {

using Catch::Contains;

/// The truck's 6-speed box, shift time 1 s.
GearboxParams truck_box() { return test::truck_params().driveline.gearbox; }

}  // namespace

TEST_CASE("a gearbox starts in neutral", "[gearbox]") {
  const Gearbox box(truck_box());
  CHECK(box.engaged() == 0);
  CHECK(box.target() == 0);
  CHECK_FALSE(box.shifting());
  CHECK(box.gear_count() == 6);
}

TEST_CASE("a shift disengages at once and engages shift_time_s later", "[gearbox]") {
  Gearbox box(truck_box());
  box.request(1, /* t_s = */ 10.0);
  CHECK(box.engaged() == 0);
  CHECK(box.target() == 1);
  CHECK(box.shifting());
  CHECK(box.shift_end_s() == 11.0);
  box.update(10.5);
  CHECK(box.engaged() == 0);
  box.update(std::nextafter(11.0, 0.0));
  CHECK(box.engaged() == 0);
  box.update(11.0);  // exactly shift_time_s after the request
  CHECK(box.engaged() == 1);
  CHECK_FALSE(box.shifting());

  // From an engaged gear: the torque path opens at the request itself.
  box.request(2, 20.0);
  CHECK(box.engaged() == 0);
  CHECK(box.target() == 2);
  box.update(20.999);
  CHECK(box.engaged() == 0);
  box.update(21.0);
  CHECK(box.engaged() == 2);
}

TEST_CASE("a late update completes the shift", "[gearbox]") {
  Gearbox box(truck_box());
  box.request(3, 0.0);
  box.update(5.0);
  CHECK(box.engaged() == 3);
}

TEST_CASE("requesting the gear already engaged or targeted changes nothing", "[gearbox]") {
  Gearbox box(truck_box());
  box.request(2, 0.0);
  box.request(2, 0.6);  // the same target again mid-shift: the shift end stays
  CHECK(box.shift_end_s() == 1.0);
  box.update(1.0);
  box.request(2, 5.0);
  CHECK(box.engaged() == 2);
  CHECK_FALSE(box.shifting());
}

TEST_CASE("a second request during a shift waits for the shift to end", "[gearbox]") {
  Gearbox box(truck_box());
  box.request(1, 0.0);
  box.request(2, 0.5);  // ignored while the first shift runs
  CHECK(box.target() == 1);
  CHECK(box.shift_end_s() == 1.0);
  box.update(1.0);
  CHECK(box.engaged() == 1);
  // The request is not queued: repeated once the shift is over, it starts its own full shift.
  box.request(2, 1.2);
  CHECK(box.engaged() == 0);
  CHECK(box.target() == 2);
  CHECK(box.shift_end_s() == Approx(2.2).margin(1e-12));
  box.update(2.2);
  CHECK(box.engaged() == 2);
}

TEST_CASE("neutral is immediate, even during a shift", "[gearbox]") {
  Gearbox box(truck_box());
  box.request(4, 0.0);
  box.update(1.0);
  REQUIRE(box.engaged() == 4);
  box.request(0, 2.0);
  CHECK(box.engaged() == 0);
  CHECK(box.target() == 0);
  CHECK_FALSE(box.shifting());

  box.request(5, 3.0);
  REQUIRE(box.shifting());
  box.request(0, 3.2);
  CHECK(box.engaged() == 0);
  CHECK_FALSE(box.shifting());
  box.update(4.0);  // the abandoned shift does not complete later
  CHECK(box.engaged() == 0);
}

TEST_CASE("a zero shift time engages at once", "[gearbox]") {
  GearboxParams p = truck_box();
  p.shift_time_s = 0.0;
  Gearbox box(p);
  box.request(3, 7.0);
  CHECK(box.engaged() == 3);
  CHECK_FALSE(box.shifting());
}

TEST_CASE("ratio and efficiency look up the forward gears", "[gearbox]") {
  const Gearbox box(truck_box());
  CHECK(box.ratio(1) == 6.75);
  CHECK(box.ratio(3) == 2.13);
  CHECK(box.ratio(6) == 0.78);
  CHECK(box.efficiency(1) == 0.96);
  CHECK(box.efficiency(5) == 0.98);
  CHECK(box.efficiency(6) == 0.965);
}

TEST_CASE("a gear that does not exist is an internal error", "[gearbox]") {
  Gearbox box(truck_box());
  CHECK_THROWS_AS(box.ratio(0), InternalError);
  CHECK_THROWS_AS(box.ratio(7), InternalError);
  CHECK_THROWS_AS(box.efficiency(-1), InternalError);
  CHECK_THROWS_AS(box.efficiency(7), InternalError);
  CHECK_THROWS_AS(box.request(7, 0.0), InternalError);
  CHECK_THROWS_AS(box.request(-1, 0.0), InternalError);
  CHECK_THROWS_WITH(box.ratio(9), Contains("gear 9 does not exist"));
  CHECK(box.engaged() == 0);  // a rejected request leaves the state alone
  CHECK_FALSE(box.shifting());
}

TEST_CASE("invalid gearbox parameters throw InputError naming the parameter", "[gearbox]") {
  GearboxParams p = truck_box();
  SECTION("no gears") {
    p.ratios.clear();
    p.efficiencies.clear();
    CHECK_THROWS_WITH(Gearbox(p), Contains("gearbox.ratios is empty"));
  }
  SECTION("efficiencies of another size") {
    p.efficiencies.pop_back();
    CHECK_THROWS_AS(Gearbox(p), InputError);
    CHECK_THROWS_WITH(Gearbox(p), Contains("gearbox.efficiencies has 5 entries; expected 6"));
  }
  SECTION("an efficiency above 1") {
    p.efficiencies[2] = 1.02;
    CHECK_THROWS_WITH(Gearbox(p), Contains("gearbox.efficiencies[2] = 1.02"));
  }
  SECTION("a zero ratio") {
    p.ratios[0] = 0.0;
    CHECK_THROWS_WITH(Gearbox(p), Contains("gearbox.ratios[0] = 0"));
  }
  SECTION("NaN shift time") {
    p.shift_time_s = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(Gearbox(p), Contains("gearbox.shift_time_s"));
  }
  SECTION("negative inertia") {
    p.inertia_kgm2 = -0.1;
    CHECK_THROWS_WITH(Gearbox(p), Contains("gearbox.inertia_kgm2 = -0.1"));
  }
  SECTION("ratios that do not decrease from first gear up") {
    p.ratios = {1.0, 1.39, 2.13, 3.6, 6.75, 0.78};
    CHECK_THROWS_WITH(Gearbox(p), Contains("gearbox.ratios[1] = 1.39 is not below gearbox.ratios[0] = 1") &&
                                      Contains("from first gear (the largest) to top gear"));
    p.ratios = {6.75, 3.6, 3.6, 1.39, 1.0, 0.78};
    CHECK_THROWS_WITH(Gearbox(p), Contains("gearbox.ratios[2] = 3.6 is not below"));
  }
}

}  // namespace wb
