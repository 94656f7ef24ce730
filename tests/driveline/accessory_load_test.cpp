#include "driveline/accessory_load.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"

namespace wb {

TEST_CASE("the accessory load: a steady part and cycles that switch at their times", "[accessories]") {
  AccessoryLoadParams p;
  p.base_torque_nm = 10.0;
  p.compressor = AccessoryCycle{30.0, 60.0, 15.0, 5.0};  // on 5-20 s, 65-80 s, ...
  p.fan = AccessoryCycle{20.0, 100.0, 40.0, 0.0};        // on 0-40 s, 100-140 s, ...
  const AccessoryLoad load(p);
  CHECK(load.torque_nm(1.0) == 30.0);    // base + fan
  CHECK(load.torque_nm(10.0) == 60.0);   // base + fan + compressor
  CHECK(load.torque_nm(30.0) == 30.0);
  CHECK(load.torque_nm(50.0) == 10.0);
  CHECK(load.torque_nm(70.0) == 40.0);
  CHECK(load.next_change_s(0.0) == 5.0);
  CHECK(load.next_change_s(5.0) == 20.0);
  CHECK(load.next_change_s(20.0) == 40.0);
  CHECK(load.next_change_s(41.0) == 65.0);
  CHECK(p.peak_torque_nm() == 60.0);
  CHECK(p.scaled(0.5).peak_torque_nm() == 30.0);
}

TEST_CASE("a steady load never changes", "[accessories]") {
  AccessoryLoadParams p;
  p.base_torque_nm = 25.0;
  const AccessoryLoad load(p);
  CHECK(load.torque_nm(1234.0) == 25.0);
  CHECK(std::isinf(load.next_change_s(0.0)));
}

TEST_CASE("invalid accessory cycles are named", "[accessories]") {
  AccessoryLoadParams p;
  p.compressor = AccessoryCycle{30.0, 10.0, 15.0, 0.0};  // on longer than its period
  CHECK_THROWS_WITH(AccessoryLoad(p), Catch::Contains("accessories.compressor.on_s = 15 is outside [0, 10]"));
}

}  // namespace wb
