#include "can/candump_log.hpp"

#include <catch2/catch.hpp>

#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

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
  CandumpReader reader(log, "bus.log");
  std::vector<CanFrame> back;
  read_all(reader, back);
  CHECK(reader.skipped_lines() == 0);
  REQUIRE(back.size() == frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    CHECK(std::abs(back[i].t_s - frames[i].t_s) <= 0.5e-6 + 1e-12);
    CHECK(back[i].id == frames[i].id);
    CHECK(back[i].extended);
    CHECK(back[i].dlc == 8);
    CHECK(back[i].data == frames[i].data);
  }
}

TEST_CASE("candump's default format: written as candump -ta prints it, and read back exactly", "[can][candump]") {
  std::ostringstream out;
  CandumpWriter writer(out, "can0", CandumpWriter::Format::kScreen);
  CanFrame dm1;
  dm1.t_s = 1717747200.123456;
  dm1.id = 0x18FEF100;
  dm1.data = {0xFF, 0x00, 0x14, 0xCF, 0xFF, 0xFF, 0xFF, 0xFF};
  writer.write(dm1);
  CanFrame standard;
  standard.t_s = 1717747200.5;
  standard.id = 0x123;
  standard.extended = false;
  standard.dlc = 2;
  standard.data = {0xAB, 0xCD, 0, 0, 0, 0, 0, 0};
  writer.write(standard);
  CHECK(out.str() ==
        "(1717747200.123456)  can0  18FEF100   [8]  FF 00 14 CF FF FF FF FF\n"
        "(1717747200.500000)  can0       123   [2]  AB CD\n");
  std::istringstream in(out.str());
  CandumpReader reader(in, "screen.log");
  std::vector<CanFrame> back;
  read_all(reader, back);
  REQUIRE(back.size() == 2);
  CHECK(back[0].t_s == dm1.t_s);
  CHECK(back[0].id == dm1.id);
  CHECK(back[0].data == dm1.data);
  CHECK(back[1].id == 0x123u);
  CHECK_FALSE(back[1].extended);
  CHECK(back[1].dlc == 2);
}

TEST_CASE("candump's default format and -L with a direction flag parse", "[can][candump]") {
  std::istringstream in(
      "(1717747200.123456)  can0  18FEF100   [8]  FF 00 14 CF FF FF FF FF\n"
      "\n"
      " (1717747200.223456)  can0  123   [2]  AB CD\r\n"
      "(1717747200.323456) can1 18F00503#FFFFFF84FFFFFFFF R\n"
      "(1717747200.423456) can1 0F1#\n"
      "(1717747200.523456) can1 0F1#R\n");
  CandumpReader reader(in, "real.log");
  std::vector<CanFrame> frames;
  read_all(reader, frames);
  CHECK(reader.skipped_lines() == 0);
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

// What a reader made of a text: its frames and its report.
struct Read {
  std::vector<CanFrame> frames;
  std::uint64_t skipped = 0;
  std::vector<InputError> bad_lines;
  std::string summary;
};
Read read_text(const std::string& text) {
  std::istringstream in(text);
  CandumpReader reader(in, "bus.log");
  Read out;
  read_all(reader, out.frames);
  out.skipped = reader.skipped_lines();
  out.bad_lines = reader.bad_lines();
  out.summary = reader.skipped_summary();
  return out;
}

TEST_CASE("a malformed candump line is skipped and reported with file and line; the frames around it are kept",
          "[can][candump]") {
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
      "(nan) can0 18FEF100#FF",            // not a time
      "(-1.0) can0 18FEF100#FF",           // before the start
      "(0.25) can0 18FEF100#FF",           // earlier than the frame before
      "(1e400) can0 18FEF100#FF",          // out of range
  };
  for (const char* bad : bad_lines) {
    INFO(bad);
    const Read r = read_text(std::string("(0.5) can0 18FEF100#FF\n\n") + bad + "\n(2.0) can0 18FEF100#01\n");
    REQUIRE(r.frames.size() == 2);
    CHECK(r.frames[1].data[0] == 0x01);
    CHECK(r.skipped == 1);
    REQUIRE(r.bad_lines.size() == 1);
    CHECK(r.bad_lines[0].where().line == 3);
    CHECK(r.summary == "1 bad line skipped of 4 in bus.log");
  }
  const Read r = read_text("(0.5) can0 18FEF100#FF\n\n(x) can0 1#\n(0.25) can0 1#\n");
  REQUIRE(r.bad_lines.size() == 2);
  CHECK(std::string(r.bad_lines[0].what()) ==
        "bus.log:3: expected '(seconds) interface ID#DATA' or '(seconds) interface ID [len] bytes', found '(x) can0 1#'");
  CHECK(std::string(r.bad_lines[1].what()) ==
        "bus.log:4: the timestamp goes back from the frame before (0.5 s), found '(0.25) can0 1#'");
}

TEST_CASE("candump: a truncated last line, a line without its line end and binary garbage", "[can][candump]") {
  Read r = read_text("(0.5) can0 18FEF100#FF\n(0.6) can0 18FEF100#0102");
  REQUIRE(r.frames.size() == 2);  // the last line has no line end, but is whole
  CHECK(r.frames[1].dlc == 2);
  r = read_text("(0.5) can0 18FEF100#FF\n(0.6) can0 18FE");
  CHECK(r.frames.size() == 1);  // cut in the middle: one bad line
  CHECK(r.skipped == 1);
  const std::string garbage(3 * LineStream::kMaxLineBytes, '\x01');  // one line far longer than any log line
  r = read_text("(0.5) can0 18FEF100#FF\n" + garbage + "\n(0.7) can0 18FEF100#FF\n");
  CHECK(r.frames.size() == 2);
  CHECK(r.skipped == 1);
  REQUIRE(r.bad_lines.size() == 1);
  CHECK(r.bad_lines[0].where().line == 2);
}

TEST_CASE("candump: timestamps read exactly as std::from_chars reads them", "[can][candump]") {
  for (const char* stamp : {"0000000001.020000", "1717747200.123456", "0.1", "12", "3.000000000000001", "123456789.987654321"}) {
    INFO(stamp);
    const Read r = read_text(std::string("(") + stamp + ") can0 1#\n");
    REQUIRE(r.frames.size() == 1);
    CHECK(r.frames[0].t_s == std::stod(stamp));
  }
}

// Lines made as they are read, so that the log is larger than anything the test keeps.
class GeneratedLog : public std::streambuf {
 public:
  explicit GeneratedLog(long lines) : left_(lines) {}

 private:
  int_type underflow() override {
    if (left_-- <= 0) return traits_type::eof();
    const int n = std::snprintf(line_, sizeof line_, "(%017.6f) can0 0CF00400#FF7D7DE02FFFFFFF\n", 0.001 * static_cast<double>(++k_));
    setg(line_, line_, line_ + n);
    return traits_type::to_int_type(line_[0]);
  }
  char line_[64];
  long left_;
  long k_ = 0;
};

long max_resident_kib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

TEST_CASE("candump: a log of any size streams: memory does not grow with the file", "[can][candump]") {
  constexpr long kLines = 1'000'000;  // 51 MB of text
  GeneratedLog text(kLines);
  std::istream in(&text);
  CandumpReader reader(in, "big.log");
  const long before = max_resident_kib();
  CanFrame frame;
  long frames = 0;
  while (reader.next(frame)) ++frames;
  CHECK(frames == kLines);
  CHECK(reader.skipped_lines() == 0);
  CHECK(max_resident_kib() - before < 8 * 1024);  // far below the file's 51 MB: the reader keeps one block
}

}  // namespace
}  // namespace wb
