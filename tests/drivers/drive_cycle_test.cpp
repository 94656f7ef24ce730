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

}  // namespace

TEST_CASE("the shipped UDDS-HDV cycle loads with its published duration and distance", "[drive_cycle]") {
  const DriveCycle cycle = DriveCycle::load_csv(kUdds);
  CHECK(cycle.name() == "udds_hdv_heavy_duty");
  CHECK(cycle.duration_s() == 1060.0);
  // PROVENANCE.md: 8.935 km (5.55 mi); 0.5 % covers the rounding of the published figures.
  CHECK(cycle.distance_m(cycle.duration_s()) == Approx(8935.0).epsilon(0.005));
  // and vmax 93.3 km/h.
  double vmax = 0.0;
  for (int t = 0; t <= 1060; ++t) vmax = std::max(vmax, cycle.speed_mps(t));
  CHECK(vmax / kKmhToMps == Approx(93.3).epsilon(0.005));
  CHECK(cycle.speed_mps(0.0) == 0.0);
  CHECK(cycle.speed_mps(2000.0) == cycle.speed_mps(1060.0));  // held past the end
}

TEST_CASE("the VECTO missions' cycles load with the duration, distance, top speed and stops of their provenance",
          "[drive_cycle]") {
  const struct {
    const char* file;
    double duration_s, distance_km, vmax_kmh;
    std::size_t stops;
  } cycles[] = {{"vecto_longhaul_40t", 5463.0, 108.22, 85.0, 6},
                {"vecto_regional_delivery_40t", 1613.0, 25.84, 85.0, 5},
                {"vecto_urban_delivery_18t", 3282.0, 27.82, 85.0, 27},
                {"vecto_urban_bus_13m", 8130.0, 39.55, 68.1, 119}};
  for (const auto& c : cycles) {
    INFO(c.file);
    const DriveCycle cycle = DriveCycle::load_csv(std::string(WB_CYCLES_DIR) + "/" + c.file + ".csv");
    CHECK(cycle.duration_s() == c.duration_s);
    CHECK(cycle.distance_m(cycle.duration_s()) == Approx(1000.0 * c.distance_km).margin(5.0));  // the figures are rounded to 10 m
    const std::vector<double>& v = cycle.table().y();
    CHECK(*std::max_element(v.begin(), v.end()) / kKmhToMps == Approx(c.vmax_kmh).margin(1e-9));
    CHECK(cycle.stops().size() == c.stops);
  }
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
    CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":4:") && Contains("t_s = 1 does not increase"));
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
    CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path) && Contains("empty"));
  }
  SECTION("a first time other than 0") {
    for (const std::string first : {"100", "-100", "0.5"}) {
      const std::string path = dir.write("late.csv", "t_s,speed_kmh\n" + first + ",0\n200,5\n");
      CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":2:1:") && Contains("t_s = " + first) &&
                                                        Contains("starts at t_s = 0"));
    }
  }
  SECTION("a time beyond the longest duration a scenario accepts") {
    for (const std::string last : {"2000000", "1e12"}) {
      const std::string path = dir.write("long.csv", "t_s,speed_kmh\n0,0\n" + last + ",5\n");
      CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":3:1:") && Contains("is outside [0, 1000000]"));
    }
  }
  SECTION("binary garbage is quoted escaped and cut, never raw") {
    std::string garbage = "t_s,speed_kmh\n0,0\n";
    for (int i = 0; i < 400; ++i) garbage += static_cast<char>((i * 37) % 256);
    const std::string path = dir.write("garbage.bin", garbage);
    try {
      DriveCycle::load_csv(path);
      FAIL("garbage was accepted");
    } catch (const InputError& e) {
      const std::string message = e.what();
      CHECK(message.size() < 400);
      for (const char ch : message) REQUIRE((static_cast<unsigned char>(ch) >= 0x20 && static_cast<unsigned char>(ch) < 0x7F));
      CHECK_THAT(message, Contains("\\x00") && Contains("'..."));
    }
  }
}

TEST_CASE("a byte-order mark before the header is accepted", "[drive_cycle]") {
  // What a spreadsheet writes when it saves "CSV UTF-8".
  ScratchDir dir;
  const DriveCycle cycle = DriveCycle::load_csv(dir.write("bom.csv", "\xEF\xBB\xBFt_s,speed_kmh\r\n0,0\r\n10,36\r\n"));
  CHECK(cycle.duration_s() == 10.0);
  CHECK(cycle.speed_mps(10.0) == Approx(10.0));
  // A BOM anywhere else is still an error, shown escaped.
  const std::string path = dir.write("bom2.csv", "t_s,speed_kmh\n\xEF\xBB\xBF" "0,0\n");
  CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains("'\\xEF\\xBB\\xBF0,0'"));
}

TEST_CASE("a cycle keeps its text as it was read", "[drive_cycle]") {
  ScratchDir dir;
  const std::string text = "t_s,speed_kmh\r\n0,0\r\n\r\n10, 53.4175 \r\n20,0";
  const DriveCycle cycle = DriveCycle::load_csv(dir.write("keep.csv", text));
  CHECK(cycle.source_text() == text);
  CHECK(cycle.table().x().size() == 3);
}

TEST_CASE("the distance a cycle covers is the integral of its speed", "[drive_cycle]") {
  // Trapezoids: 0 → 36 km/h (10 m/s) in 10 s is 50 m, 10 s at 10 m/s is 100 m, 10 → 0 in 10 s 50 m.
  const DriveCycle cycle("trap", LinearTable({0.0, 10.0, 20.0, 30.0}, {0.0, 10.0, 10.0, 0.0}));
  CHECK(cycle.distance_m(30.0) == Approx(200.0));
  CHECK(cycle.distance_m(5.0) == Approx(12.5));   // ½·5 m/s·5 s
  CHECK(cycle.distance_m(15.0) == Approx(100.0));
  CHECK(cycle.distance_m(40.0) == Approx(200.0));  // standing still past the end
  const DriveCycle cruise("cruise", LinearTable({0.0, 10.0}, {5.0, 5.0}));
  CHECK(cruise.distance_m(20.0) == Approx(100.0));  // the last speed held past the end
}

// std::from_chars accepts "inf": the reader must refuse it itself, as bad input at its line, before
// LinearTable's internal check would call it a bug.
TEST_CASE("a non-finite time gives InputError with file and line", "[drive_cycle]") {
  ScratchDir dir;
  const std::string path = dir.write("inf.csv", "t_s,speed_kmh\n0,0\ninf,5\n");
  CHECK_THROWS_AS(DriveCycle::load_csv(path), InputError);
  CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":3:"));
}

// The first row has nothing to compare with: a NaN there must be blamed on its own line, not on the
// next row's "does not increase".
TEST_CASE("a NaN first time is blamed on its own line", "[drive_cycle]") {
  ScratchDir dir;
  const std::string path = dir.write("nan_time.csv", "t_s,speed_kmh\nnan,0\n1,5\n");
  CHECK_THROWS_WITH(DriveCycle::load_csv(path), Contains(path + ":2:"));
}

}  // namespace wb
