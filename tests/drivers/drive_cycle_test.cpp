#include "drivers/drive_cycle.hpp"


#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/temp_dir.hpp"

#include "core/error.hpp"
#include "core/units.hpp"

namespace fs = std::filesystem;

namespace wb {
namespace {

using Catch::Contains;

const std::string kUdds = std::string(WB_CYCLES_DIR) + "/udds_hdv_heavy_duty.csv";

using ScratchDir = test::TempDir;

/// ∫v dt of a cycle sampled on whole seconds: the table is linear between breakpoints, so the
/// trapezoid rule over 1 s steps is exact for 1 Hz data.
double distance_m(const DriveCycle& cycle) {
  double sum = 0.0;
  const int n = static_cast<int>(cycle.duration_s());
  for (int t = 0; t < n; ++t) sum += 0.5 * (cycle.speed_mps(t) + cycle.speed_mps(t + 1.0));
  return sum;
}

}  // namespace

TEST_CASE("the shipped UDDS-HDV cycle loads with its published duration and distance", "[drive_cycle]") {
  const DriveCycle cycle = DriveCycle::load_csv(kUdds);
  CHECK(cycle.name() == "udds_hdv_heavy_duty");
  CHECK(cycle.duration_s() == 1060.0);
  // PROVENANCE.md: 8.935 km (5.55 mi); 0.5 % covers the rounding of the published figures.
  CHECK(distance_m(cycle) == Approx(8935.0).epsilon(0.005));
  // and vmax 93.3 km/h.
  double vmax = 0.0;
  for (int t = 0; t <= 1060; ++t) vmax = std::max(vmax, cycle.speed_mps(t));
  CHECK(vmax / kKmhToMps == Approx(93.3).epsilon(0.005));
  CHECK(cycle.speed_mps(0.0) == 0.0);
  CHECK(cycle.speed_mps(2000.0) == cycle.speed_mps(1060.0));  // held past the end
}

TEST_CASE("a cycle converts km/h to m/s and interpolates", "[drive_cycle]") {
  ScratchDir dir;
  const DriveCycle cycle =
      DriveCycle::load_csv(dir.write("ramp.csv", "t_s,speed_kmh\n0,0\n10,36\n\n20, 36 \n30,0\n"));
  CHECK(cycle.name() == "ramp");
  CHECK(cycle.duration_s() == 30.0);
  // 36 km/h = 10 m/s; halfway up the ramp 5 m/s. Tolerance 1e-12 m/s (rounding).
  CHECK(cycle.speed_mps(10.0) == Approx(10.0).epsilon(1e-12));
  CHECK(cycle.speed_mps(5.0) == Approx(5.0).epsilon(1e-12));
  CHECK(cycle.speed_mps(25.0) == Approx(5.0).epsilon(1e-12));
  CHECK(cycle.speed_mps(-3.0) == 0.0);
}

TEST_CASE("a cycle with CRLF line ends loads", "[drive_cycle]") {
  ScratchDir dir;
  const DriveCycle cycle = DriveCycle::load_csv(dir.write("crlf.csv", "t_s,speed_kmh\r\n0,0\r\n10,18\r\n"));
  CHECK(cycle.speed_mps(10.0) == Approx(5.0).epsilon(1e-12));
}

TEST_CASE("the target acceleration is a central difference", "[drive_cycle]") {
  // 0 → 10 m/s in 10 s: 1 m/s² on the ramp, 0.5 m/s² with a ±1 s window centred on its end.
  const DriveCycle cycle("ramp", LinearTable({0.0, 10.0, 20.0}, {0.0, 10.0, 10.0}));
  CHECK(cycle.accel_mps2(5.0, 1.0) == Approx(1.0).epsilon(1e-12));
  CHECK(cycle.accel_mps2(10.0, 1.0) == Approx(0.5).epsilon(1e-12));
  CHECK(cycle.accel_mps2(15.0, 1.0) == Approx(0.0).margin(1e-12));
  CHECK(cycle.accel_mps2(0.0, 0.5) == Approx(0.5).epsilon(1e-12));  // flat before the start
}

TEST_CASE("malformed cycle files give InputError with file and line", "[drive_cycle]") {
  ScratchDir dir;
  SECTION("a missing file") {
    const std::string path = dir.write("x.csv", "") + ".missing";
    CHECK_THROWS_AS(DriveCycle::load_csv(path), InputError);
    CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path) && Contains("cannot open"));
  }
  SECTION("a bad header") {
    const std::string path = dir.write("header.csv", "time,speed\n0,0\n1,1\n");
    CHECK_THROWS_AS(DriveCycle::load_csv(path), InputError);
    CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":1:") && Contains("t_s,speed_kmh"));
  }
  SECTION("a non-numeric row") {
    const std::string path = dir.write("text.csv", "t_s,speed_kmh\n0,0\n1,fast\n2,3\n");
    CHECK_THROWS_AS(DriveCycle::load_csv(path), InputError);
    CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":3:") && Contains("1,fast"));
  }
  SECTION("a row without a comma, counted after a blank line") {
    const std::string path = dir.write("comma.csv", "t_s,speed_kmh\n0,0\n\n1 3\n");
    CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":4:"));
  }
  SECTION("trailing garbage after a number") {
    const std::string path = dir.write("garbage.csv", "t_s,speed_kmh\n0,0\n1,3,4\n");
    CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":3:"));
  }
  SECTION("a negative speed") {
    const std::string path = dir.write("negative.csv", "t_s,speed_kmh\n0,0\n1,5\n2,-1\n");
    CHECK_THROWS_AS(DriveCycle::load_csv(path), InputError);
    CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":4:") && Contains("speed_kmh = -1") &&
                                                      Contains("[0, 400)"));
  }
  SECTION("a NaN speed") {
    const std::string path = dir.write("nan.csv", "t_s,speed_kmh\n0,0\n1,nan\n");
    CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":3:"));
  }
  SECTION("a time that does not increase") {
    const std::string path = dir.write("time.csv", "t_s,speed_kmh\n0,0\n1,5\n1,6\n");
    CHECK_THROWS_AS(DriveCycle::load_csv(path), InputError);
    CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":4:") && Contains("t_s does not increase"));
  }
  SECTION("a time that goes back") {
    const std::string path = dir.write("back.csv", "t_s,speed_kmh\n0,0\n2,5\n1,6\n");
    CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":4:"));
  }
  SECTION("a single row") {
    const std::string path = dir.write("short.csv", "t_s,speed_kmh\n0,0\n");
    CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path) && Contains("at least two rows"));
  }
  SECTION("an empty file") {
    const std::string path = dir.write("empty.csv", "");
    CHECK_THROWS_AS(DriveCycle::load_csv(path), InputError);
  }
}

// A time of "inf" parses (std::from_chars accepts it), passes "t_s increases" and reaches
// LinearTable, whose finiteness WB_CHECK throws InternalError ("a bug in weighbridge", exit 3)
// instead of an InputError naming the file and line.
TEST_CASE("a non-finite time gives InputError with file and line", "[drive_cycle]") {
  ScratchDir dir;
  const std::string path = dir.write("inf.csv", "t_s,speed_kmh\n0,0\ninf,5\n");
  CHECK_THROWS_AS(DriveCycle::load_csv(path), InputError);
  CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":3:"));
}

// "nan" as the first time is accepted (there is nothing to compare it with); the next row is then
// blamed: "line 3: t_s does not increase", although line 2 is the bad one.
TEST_CASE("a NaN first time is blamed on its own line", "[drive_cycle]") {
  ScratchDir dir;
  const std::string path = dir.write("nan_time.csv", "t_s,speed_kmh\nnan,0\n1,5\n");
  CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":2:"));
}

}  // namespace wb
