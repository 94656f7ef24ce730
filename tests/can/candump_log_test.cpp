#include "can/candump_log.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

#include "bus_test_support.hpp"
#include "core/error.hpp"

namespace wb {
namespace {

TEST_CASE("candump -L line format", "[can][candump]") {
  std::ostringstream out;
  CandumpWriter writer(out);
  CanFrame eec1;
  eec1.t_s = 1.02;
  eec1.id = 0x0CF00400;
  eec1.data = {0xFF, 0x7D, 0x7D, 0xE0, 0x2F, 0xFF, 0xFF, 0xFF};
  writer.write(eec1);
  CanFrame standard;
  standard.t_s = 1717747200.123456;
  standard.id = 0x7DF;
  standard.extended = false;
  standard.dlc = 3;
  standard.data = {0x02, 0x01, 0x0D};
  CandumpWriter vcan(out, "vcan1");
  vcan.write(standard);
  CHECK(out.str() ==
        "(0000000001.020000) can0 0CF00400#FF7D7DE02FFFFFFF\n"
        "(1717747200.123456) vcan1 7DF#02010D\n");
}

TEST_CASE("candump write then read round-trips exactly", "[can][candump]") {
  CanBus bus = test::truck_bus(test::truck_bus_options(), SensorOptions{}, /* reference_torque_nm = */ 2000.0, /* seed = */ 3);
  const auto frames = test::run_bus(bus, /* duration_s = */ 5.0, /* tick_s = */ 0.01);
  std::stringstream log;
  CandumpWriter writer(log);
  for (const CanFrame& f : frames) writer.write(f);
  const auto back = read_candump(log, "bus.log");
  REQUIRE(back.size() == frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    CHECK(std::abs(back[i].t_s - frames[i].t_s) <= 0.5e-6 + 1e-12);
    CHECK(back[i].id == frames[i].id);
    CHECK(back[i].extended);
    CHECK(back[i].dlc == 8);
    CHECK(back[i].data == frames[i].data);
  }
}

TEST_CASE("candump's default format and -L with a direction flag parse", "[can][candump]") {
  std::istringstream in(
      "(1717747200.123456)  can0  18FEF100   [8]  FF 00 14 CF FF FF FF FF\n"
      "\n"
      " (1717747200.223456)  can0  123   [2]  AB CD\r\n"
      "(1717747200.323456) can1 18F00503#FFFFFF84FFFFFFFF R\n"
      "(1717747200.423456) can1 0F1#\n");
  const auto frames = read_candump(in, "real.log");
  REQUIRE(frames.size() == 4);
  CHECK(frames[0].t_s == Approx(1717747200.123456).epsilon(1e-15));
  CHECK(frames[0].id == 0x18FEF100u);
  CHECK(frames[0].extended);
  CHECK(frames[0].dlc == 8);
  CHECK(frames[0].data[2] == 0x14);
  CHECK(frames[0].data[3] == 0xCF);
  CHECK(frames[1].id == 0x123u);
  CHECK_FALSE(frames[1].extended);
  CHECK(frames[1].dlc == 2);
  CHECK(frames[1].data == std::array<std::uint8_t, 8>{0xAB, 0xCD, 0, 0, 0, 0, 0, 0});
  CHECK(frames[2].id == 0x18F00503u);
  CHECK(frames[2].data[3] == 0x84);
  CHECK(frames[3].dlc == 0);
}

TEST_CASE("a malformed candump line throws InputError with file and line", "[can][candump]") {
  const char* bad_lines[] = {
      "(1.0) can0 18FEF100#FF0",           // odd number of hex digits
      "(1.0) can0 18FEF100#FF00FF00FF00FF00FF",  // 9 bytes
      "1.0 can0 18FEF100#FF",              // no parentheses
      "(1.0) can0 18FEF100 [8] FF 00",     // fewer bytes than its length
      "(1.0) can0 G8FEF100#FF",            // not hex
      "(1.0) can0 3FFFFFFF#FF",            // beyond 29 bits
      "(1.0) can0 800#FF",                 // beyond 11 bits
      "(1.0) can0",                        // nothing after the interface
      "(1.0) can0 18FEF100#FF X",          // unknown flag
  };
  for (const char* bad : bad_lines) {
    INFO(bad);
    std::istringstream in(std::string("(0.5) can0 18FEF100#FF\n\n") + bad + "\n");
    CHECK_THROWS_AS(read_candump(in, "bus.log"), InputError);
  }
  std::istringstream in("(0.5) can0 18FEF100#FF\n\n(x) can0 1#\n");
  CHECK_THROWS_WITH(read_candump(in, "bus.log"),
                    "bus.log:3: expected '(seconds) interface ID#DATA' or '(seconds) interface ID "
                    "[len] bytes', found '(x) can0 1#'");
}

}  // namespace
}  // namespace wb
