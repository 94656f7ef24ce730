#include "core/parameter_check.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace wb {
namespace {

using Catch::Contains;
using V = std::vector<double>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TEST_CASE("check_range accepts values in the closed range", "[parameter_check]") {
  CHECK_NOTHROW(check_range("engine.inertia_kgm2", 0.0, 0.0, 100.0));
  CHECK_NOTHROW(check_range("engine.inertia_kgm2", 1.35, 0.0, 100.0));
  CHECK_NOTHROW(check_range("engine.inertia_kgm2", 100.0, 0.0, 100.0));
}

TEST_CASE("check_range names the parameter, the value and the range", "[parameter_check]") {
  CHECK_THROWS_AS(check_range("engine.inertia_kgm2", -1.0, 0.0, 100.0), InputError);
  CHECK_THROWS_WITH(check_range("engine.inertia_kgm2", -1.0, 0.0, 100.0),
                    "engine.inertia_kgm2 = -1 is outside [0, 100]");
  CHECK_THROWS_WITH(check_range("gearbox.shift_time_s", 12.5, 0.0, 10.0),
                    Contains("gearbox.shift_time_s") && Contains("12.5") && Contains("[0, 10]"));
  CHECK_THROWS_WITH(check_range("body.mass_kg", 1e7, 100.0, 2e5), Contains("body.mass_kg = 10000000") &&
                                                                        Contains("[100, 200000]"));
}

TEST_CASE("check_range rejects NaN and infinities beyond finite bounds", "[parameter_check]") {
  CHECK_THROWS_AS(check_range("x", kNaN, -1e300, 1e300), InputError);
  CHECK_THROWS_WITH(check_range("road.grade_pct", kNaN, -30.0, 30.0),
                    Contains("road.grade_pct") && Contains("nan") && Contains("[-30, 30]"));
  CHECK_THROWS_AS(check_range("x", kNaN, -kInf, kInf), InputError);
  CHECK_THROWS_AS(check_range("x", kInf, 0.0, 1e300), InputError);
  CHECK_THROWS_AS(check_range("x", -kInf, -1e300, 0.0), InputError);
}

// The header says "value must be finite and in [lo, hi]". Since check_range became
// require_in(Interval::closed(lo, hi)) (commit 6382a84) it tests lo <= x <= hi only, so an infinite
// value passes when the bound is infinite. (No caller passes an infinite bound today.)
TEST_CASE("check_range rejects infinities even with an infinite bound", "[parameter_check]") {
  CHECK_THROWS_AS(check_range("x", kInf, 0.0, kInf), InputError);
  CHECK_THROWS_AS(check_range("x", -kInf, -kInf, 0.0), InputError);
}

TEST_CASE("require_in honours open and closed ends", "[parameter_check]") {
  CHECK_NOTHROW(require_in("reference_torque_nm", 700.0, Interval::open_closed(0.0, 64255.0)));
  CHECK_NOTHROW(require_in("reference_torque_nm", 64255.0, Interval::open_closed(0.0, 64255.0)));
  CHECK_THROWS_WITH(require_in("reference_torque_nm", 0.0, Interval::open_closed(0.0, 64255.0)),
                    "reference_torque_nm = 0 is outside (0, 64255]");
  CHECK_THROWS_WITH(require_in("speed_kmh", 400.0, Interval::closed_open(0.0, 400.0)),
                    "speed_kmh = 400 is outside [0, 400)");
  CHECK_THROWS_AS(require_in("x", kNaN, Interval::closed(-kInf, kInf)), InputError);
  CHECK_FALSE(Interval::closed(0.0, 1.0).contains(kNaN));
  CHECK(Interval::closed(0.0, 1.0).contains(1.0));
  CHECK_FALSE(Interval::closed_open(0.0, 1.0).contains(1.0));
  CHECK(Interval::closed(0.0, 1.0).str() == "[0, 1]");
}

TEST_CASE("check_values names the offending entry", "[parameter_check]") {
  CHECK_NOTHROW(check_values("gearbox.ratios", V{6.75, 3.6, 1.0}, 0.05, 50.0));
  CHECK_NOTHROW(check_values("gearbox.ratios", V{}, 0.05, 50.0));
  CHECK_THROWS_WITH(check_values("gearbox.ratios", V{6.75, 3.6, 0.0}, 0.05, 50.0),
                    "gearbox.ratios[2] = 0 is outside [0.05, 50]");
  CHECK_THROWS_WITH(check_values("gearbox.efficiencies", V{0.9, kNaN}, 0.5, 1.0),
                    Contains("gearbox.efficiencies[1]") && Contains("nan"));
}

TEST_CASE("check_size names the parameter and both sizes", "[parameter_check]") {
  CHECK_NOTHROW(check_size("gearbox.efficiencies", 6, 6));
  CHECK_THROWS_AS(check_size("gearbox.efficiencies", 5, 6), InputError);
  CHECK_THROWS_WITH(check_size("gearbox.efficiencies", 5, 6), "gearbox.efficiencies has 5 entries; expected 6");
}

TEST_CASE("check_table accepts strictly increasing breakpoints", "[parameter_check]") {
  CHECK_NOTHROW(check_table("engine.speed_radps", V{62.8, 104.7, 272.3}, 3, /* min = */ 0.0));
  CHECK_NOTHROW(check_table("road.distance_m", V{0.0}, 1, /* min = */ 0.0));
}

TEST_CASE("check_table rejects non-increasing, out-of-range, NaN, empty and mis-sized breakpoints",
          "[parameter_check]") {
  CHECK_THROWS_WITH(check_table("road.distance_m", V{0.0, 100.0, 100.0}, 3, 0.0),
                    Contains("road.distance_m[2] = 100") && Contains("increase strictly"));
  CHECK_THROWS_WITH(check_table("road.distance_m", V{0.0, 100.0, 50.0}, 3, 0.0),
                    Contains("road.distance_m[2] = 50") && Contains("increase"));
  CHECK_THROWS_WITH(check_table("road.distance_m", V{-1.0, 100.0}, 2, 0.0),
                    Contains("road.distance_m[0] = -1 is outside [0, "));
  CHECK_THROWS_WITH(check_table("road.distance_m", V{0.0, kNaN}, 2, 0.0),
                    Contains("road.distance_m[1]") && Contains("nan"));
  CHECK_THROWS_WITH(check_table("road.distance_m", V{}, 0, 0.0), Contains("road.distance_m is empty"));
  CHECK_THROWS_WITH(check_table("engine.speed_radps", V{1.0, 2.0}, 3, 0.0),
                    "engine.speed_radps has 2 entries; expected 3");
}

TEST_CASE("format_number prints short forms", "[parameter_check]") {
  CHECK(format_number(0.0) == "0");
  CHECK(format_number(-1.0) == "-1");
  CHECK(format_number(0.05) == "0.05");
  CHECK(format_number(200000.0) == "200000");
  CHECK(format_number(1.35) == "1.35");
}

// A value just outside a range must not print as the bound itself ("x = 1 is outside [0, 1]"),
// and a value that is exactly a short decimal must print as that decimal, not in 17 digits.
TEST_CASE("format_number writes the shortest decimal that round-trips", "[parameter_check]") {
  CHECK(format_number(0.1) == "0.1");
  CHECK(format_number(14.8382) == "14.8382");
  CHECK(format_number(0.1 + 0.2) == "0.30000000000000004");
  CHECK(format_number(1e-7) == "1e-07");
  for (const double value : {0.1 + 0.2, 1.0 + 1e-11, 2.0 / 3.0, 9.80665e-7}) {
    CAPTURE(value);
    CHECK(std::stod(format_number(value)) == value);
  }
  CHECK_THROWS_WITH(check_range("x", 1.0 + 1e-11, 0.0, 1.0), !Contains("x = 1 is"));
}

}  // namespace wb
