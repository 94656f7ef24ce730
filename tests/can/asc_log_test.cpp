#include "can/asc_log.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "bus_test_support.hpp"
#include "can/log_file.hpp"
#include "tests/support/temp_dir.hpp"

namespace wb {
namespace {

struct Read {
  std::vector<CanFrame> frames;
  std::uint64_t skipped = 0;
  std::vector<InputError> bad_lines;
};
Read read_asc(const std::string& text) {
  std::istringstream in(text);
  AscReader reader(in, "bus.asc");
  Read out;
  read_all(reader, out.frames);
  out.skipped = reader.skipped_lines();
  out.bad_lines = reader.bad_lines();
  return out;
}

const std::string kHeader =
    "date Thu Jan 1 12:00:00.000 am 1970\nbase hex  timestamps absolute\ninternal events logged\n"
    "Begin Triggerblock Thu Jan 1 12:00:00.000 am 1970\n   0.000000 Start of measurement\n";

TEST_CASE("ASC lines as python-can's ASCWriter writes them", "[can][asc]") {
  std::ostringstream out;
  {
    AscWriter writer(out, 1717747200);
    CanFrame eec1;
    eec1.t_s = 1.02;
    eec1.id = 0x0CF00400;
    eec1.data = {0xFF, 0x7D, 0x7D, 0xE0, 0x2F, 0xFF, 0xFF, 0xFF};
    writer.write(eec1);
    CanFrame standard;
    standard.t_s = 1234.5;
    standard.id = 0x7DF;
    standard.extended = false;
    standard.dlc = 3;
    standard.data = {0x02, 0x01, 0x0D};
    writer.write(standard);
  }
  CHECK(out.str() ==
        "date Fri Jun 7 08:00:00.000 am 2024\n"
        "base hex  timestamps absolute\n"
        "internal events logged\n"
        "Begin Triggerblock Fri Jun 7 08:00:00.000 am 2024\n"
        "   0.000000 Start of measurement\n"
        "  1.020000 1  CF00400x        Rx   d 8 FF 7D 7D E0 2F FF FF FF\n"
        "1234.500000 1  7DF             Rx   d 3 02 01 0D\n"
        "End TriggerBlock\n");
}

TEST_CASE("ASC write then read round-trips exactly", "[can][asc]") {
  CanBus bus = test::truck_bus(test::truck_bus_options(), SensorOptions{}, /* reference_torque_nm = */ 2000.0, /* seed = */ 3);
  const auto frames = test::run_bus(bus, /* duration_s = */ 5.0, /* tick_s = */ 0.01);
  std::ostringstream text;
  {
    AscWriter writer(text);
    for (const CanFrame& f : frames) writer.write(f);
  }
  const Read back = read_asc(text.str());
  CHECK(back.skipped == 0);
  REQUIRE(back.frames.size() == frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    CHECK(std::abs(back.frames[i].t_s - frames[i].t_s) <= 0.5e-6 + 1e-12);
    CHECK(back.frames[i].id == frames[i].id);
    CHECK(back.frames[i].extended);
    CHECK(back.frames[i].data == frames[i].data);
  }
}

TEST_CASE("ASC as CANoe writes it: the events that are not frames are passed over", "[can][asc]") {
  const Read r = read_asc(
      "date Wed Jun 7 08:00:00.000 am 2024\nbase hex  timestamps absolute\nno internal events logged\n"
      "// version 13.0.0\nBegin TriggerBlock Wed Jun 7 08:00:00.000 am 2024\n"
      "   0.000000 Start of measurement\n"
      "   0.001234 1  Statistic: D 0 R 0 XD 0 XR 0 E 0 O 0 B 0.00%\n"
      "   0.010000 1  CF00400x        Rx   d 8 F0 7D 82 40 1E FF FF FF  Length = 279910 BitCount = 144 ID = 217056256x\r\n"
      "   0.012000 2  7DF             Tx   d 2 02 01\n"
      "   0.013000 1  ErrorFrame\n"
      "   0.014000 1  7DF             Rx   r\n"
      "   0.015000 CANFD   1 Rx   18FEF100x  1 0 8  8 FF 00 14 CF FF FF FF FF   0    0      1000\n"
      "   0.016000 1  J1939TP FEE3p 6 0 0 - Rx d 39 00 01 02 03\n"
      "End TriggerBlock\n");
  CHECK(r.skipped == 0);
  REQUIRE(r.frames.size() == 2);
  CHECK(r.frames[0].t_s == 0.01);
  CHECK(r.frames[0].id == 0x0CF00400u);
  CHECK(r.frames[0].extended);
  CHECK(r.frames[0].data[0] == 0xF0);
  CHECK(r.frames[0].data[7] == 0xFF);
  CHECK(r.frames[1].id == 0x7DFu);
  CHECK_FALSE(r.frames[1].extended);
  CHECK(r.frames[1].dlc == 2);
}

TEST_CASE("ASC in decimal with relative timestamps", "[can][asc]") {
  const Read r = read_asc(
      "date Thu Jan 1 12:00:00.000 am 1970\nbase dec  timestamps relative\ninternal events logged\n"
      "   0.010000 1  217056256x      Rx   d 8 255 125 125 224 47 255 255 255\n"
      "   0.010000 1  291             Rx   d 2 171 205\n");
  CHECK(r.skipped == 0);
  REQUIRE(r.frames.size() == 2);
  CHECK(r.frames[0].id == 0x0CF00400u);
  CHECK(r.frames[0].data[3] == 0xE0);
  CHECK(r.frames[1].t_s == Approx(0.02).margin(1e-15));
  CHECK(r.frames[1].id == 291u);
  CHECK(r.frames[1].data[1] == 0xCD);
}

TEST_CASE("a malformed ASC line is skipped and reported with file and line; the frames around it are kept", "[can][asc]") {
  const char* bad_lines[] = {
      "   0.500000 1  G00x            Rx   d 8 FF FF FF FF FF FF FF FF",  // not hex
      "   0.500000 1  CF00400x        Rx   d 9 FF FF FF FF FF FF FF FF FF",  // more than 8 bytes
      "   0.500000 1  CF00400x        Rx   d 8 FF FF",                    // fewer bytes than its length
      "   0.500000 1  CF00400x        Rx   d 8 FF FF FF FF FF FF FF 1FF",  // not a byte
      "   0.500000 1  800             Rx   d 1 FF",                       // beyond 11 bits
      "   0.500000 1  3FFFFFFFx       Rx   d 1 FF",                       // beyond 29 bits
      "   0.500000 1  CF00400x        Rx   x 1 FF",                       // neither data nor remote
      "   0.050000 1  CF00400x        Rx   d 1 FF",                       // earlier than the frame before
      "base oct  timestamps absolute",                                 // no such base
      "garbage",                                                       // not a line of the format
  };
  for (const char* bad : bad_lines) {
    INFO(bad);
    const Read r = read_asc(kHeader + "   0.100000 1  CF00400x        Rx   d 1 01\n" + bad +
                            "\n   1.000000 1  CF00400x        Rx   d 1 02\nEnd TriggerBlock\n");
    REQUIRE(r.frames.size() == 2);
    CHECK(r.frames[1].data[0] == 0x02);
    CHECK(r.skipped == 1);
    REQUIRE(r.bad_lines.size() == 1);
    CHECK(r.bad_lines[0].where().line == 7);
  }
  const Read r = read_asc(kHeader + "   0.100000 1  CF00400x        Rx   d 8 FF\n");
  REQUIRE(r.bad_lines.size() == 1);
  CHECK(std::string(r.bad_lines[0].what()) ==
        "bus.asc:6: expected 'seconds channel ID[x] Rx|Tx d DLC bytes', found '   0.100000 1  CF00400x        Rx   d 8 FF'");
}

TEST_CASE("a log is read by its name: .asc as ASC, anything else as candump; a missing one is refused", "[can][asc]") {
  test::TempDir dir;
  dir.write("bus.asc", kHeader + "   0.100000 1  CF00400x        Rx   d 1 01\n");
  dir.write("bus.log", "(0.1) can0 0CF00400#01\n(0.2) can0 0CF00400#02\n");
  CanFrame frame;
  LogFile asc(dir.file("bus.asc"));
  long n = 0;
  while (asc.next(frame)) ++n;
  CHECK(n == 1);
  LogFile candump(dir.file("bus.log"));
  n = 0;
  while (candump.next(frame)) ++n;
  CHECK(n == 2);
  CHECK_THROWS_WITH(LogFile(dir.file("none.log")), Catch::Contains("none.log: cannot open the log for reading"));
  CHECK_THROWS_AS(LogFile(dir.path().string()), InputError);
}

}  // namespace
}  // namespace wb
