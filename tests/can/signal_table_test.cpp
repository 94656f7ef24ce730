#include "can/signal_table.hpp"

#include <catch2/catch.hpp>

#include <sstream>

#include "can/dbc_reader.hpp"
#include "can/dbc_writer.hpp"
#include "core/error.hpp"

namespace wb {
namespace {

const MessageCatalog& sample() {
  static const MessageCatalog catalog = read_dbc_file(WB_SAMPLE_DBC);
  return catalog;
}

const MessageCatalog& truck_from_dbc() {
  static const MessageCatalog catalog = [] {
    std::stringstream dbc;
    write_dbc(dbc, message_catalog("j1939_truck"));
    return read_dbc(dbc, "truck.dbc");
  }();
  return catalog;
}

CanFrame frame(double t_s, std::uint32_t id, bool extended, std::array<std::uint8_t, 8> data, std::uint8_t dlc = 8) {
  CanFrame f;
  f.t_s = t_s;
  f.id = id;
  f.extended = extended;
  f.dlc = dlc;
  f.data = data;
  return f;
}

// A list of frames as a FrameSource.
class Frames final : public FrameSource {
 public:
  explicit Frames(std::vector<CanFrame> frames) : frames_(std::move(frames)) {}
  bool next(CanFrame& f) override {
    if (at_ == frames_.size()) return false;
    f = frames_[at_++];
    return true;
  }

 private:
  std::vector<CanFrame> frames_;
  std::size_t at_ = 0;
};

std::string csv_of(const MessageCatalog& catalog, const std::vector<std::string>& names, std::vector<CanFrame> frames,
                   int sa = SignalTable::kAnySource) {
  SignalTable table(catalog, names, sa, "t.dbc");
  Frames source(std::move(frames));
  std::ostringstream out;
  write_signal_csv(source, table, out);
  return out.str();
}

std::string error_of(const MessageCatalog& catalog, const std::vector<std::string>& names, int sa = SignalTable::kAnySource) {
  try {
    SignalTable(catalog, names, sa, "t.dbc");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST_CASE("every signal of a DBC as a column named MESSAGE.SIGNAL [unit]", "[can][signal_table]") {
  const SignalTable table(sample(), {}, SignalTable::kAnySource, "t.dbc");
  CHECK(table.header() ==
        "t_s,ENGINE.Speed [rpm],ENGINE.Temp [degC],ENGINE.Pressure [kPa],ENGINE.Torque [Nm],MUX.Mode,MUX.ValueA [V],"
        "MUX.ValueB [A],MUX.Gear,FLOATS.Ratio,DOUBLES.Precise [m]");
}

TEST_CASE("a row per frame that carries a selected signal, values held, choices by name", "[can][signal_table]") {
  const std::string csv = csv_of(sample(), {"Speed", "ENGINE.Temp", "Mode", "ValueA", "ValueB", "Gear"},
                                 {
                                     // 1000 rpm (0x1F40 × 0.125); Temp −10 − 40 = −50: VAL_ "Cold, very" (quoted: a comma).
                                     frame(0.5, 100, false, {0x40, 0x1F, 0xF6, 0xAB, 0xC0, 0xFF, 0x38, 0}),
                                     frame(0.6, 0x7FF, false, {}),  // unknown: no row
                                     // Mode 1 "ModeA": ValueA 0x1234 × 0.01 = 46.6 V, Gear 5.
                                     frame(1.0, 0x18FEF1FE, true, {0x01, 0x34, 0x12, 0x05}),
                                     // Mode 2 "ModeB": ValueB = −1; ValueA keeps 46.6; Gear 7.
                                     frame(1.25, 0x18FEF1FE, true, {0x02, 0xFF, 0xFF, 0x07}),
                                     // Mode 3 (no name): neither ValueA nor ValueB; Temp 0x00 − 40 = −40.
                                     frame(2.0, 0x18FEF1FE, true, {0x03, 0x00, 0x00, 0x01}),
                                     frame(2.5, 100, false, {0x40, 0x1F, 0x00}, /* dlc = */ 3),
                                     // Too short for Temp (byte 2) and Speed: not carried, no row.
                                     frame(3.0, 100, false, {0x40}, /* dlc = */ 1),
                                 });
  CHECK(csv ==
        "t_s,ENGINE.Speed [rpm],ENGINE.Temp [degC],MUX.Mode,MUX.ValueA [V],MUX.ValueB [A],MUX.Gear\n"
        "0.500000,1000,\"Cold, very\",,,,\n"
        "1.000000,1000,\"Cold, very\",ModeA,46.6,,5\n"
        "1.250000,1000,\"Cold, very\",ModeB,46.6,-1,7\n"
        "2.000000,1000,\"Cold, very\",3,46.6,-1,1\n"
        "2.500000,1000,-40,3,46.6,-1,1\n");
}

TEST_CASE("J1939 frames: matched by PGN from any source address, or only from the one asked for", "[can][signal_table]") {
  // EEC1 (PGN 61444) from SA 0x00 and 0x21: speed 8000 × 0.125 = 1000 rpm, then 0xFFFF "NotAvailable";
  // torque 0xFB is reserved (NaN, no VAL_ name).
  const std::vector<CanFrame> frames = {
      frame(0.0, 0x0CF00400, true, {0, 0, 0x7D, 0x40, 0x1F}),  // torque 125 − 125 = 0 %
      frame(0.1, 0x0CF00421, true, {0, 0, 0xFB, 0xFF, 0xFF}),
      frame(0.2, 0x0CF00400, true, {0, 0, 0xFE, 0x80, 0x25}),  // torque error; 0x2580 = 9600 → 1200 rpm
  };
  CHECK(csv_of(truck_from_dbc(), {"EngineSpeed", "ActualEnginePercentTorque"}, frames) ==
        "t_s,EEC1.EngineSpeed [rpm],EEC1.ActualEnginePercentTorque [%]\n"
        "0.000000,1000,0\n"
        "0.100000,NotAvailable,NaN\n"
        "0.200000,1200,Error\n");
  CHECK(csv_of(truck_from_dbc(), {"EEC1.EngineSpeed"}, frames, 0x21) ==
        "t_s,EEC1.EngineSpeed [rpm]\n"
        "0.100000,NotAvailable\n");
}

TEST_CASE("unknown signal names list the nearest; a source address needs a J1939 DBC", "[can][signal_table]") {
  CHECK(error_of(sample(), {"Sped"}) == "--signals: 't.dbc' has no signal 'Sped'; the nearest are Speed, Gear, Mode, Temp, Ratio");
  CHECK_THAT(error_of(sample(), {"ENGINE.Tmp"}), Catch::StartsWith("--signals: 't.dbc' has no signal 'ENGINE.Tmp'; the nearest are ENGINE.Temp,"));
  CHECK_THAT(error_of(sample(), {}, 0x00), Catch::StartsWith("--source-address: 't.dbc' is not a J1939 DBC"));
  CHECK(error_of(truck_from_dbc(), {"EngineSpeed"}, 0x00) == "no error");
}

TEST_CASE("source addresses as a user types them", "[can][signal_table]") {
  CHECK(parse_source_address("0") == 0);
  CHECK(parse_source_address("33") == 33);
  CHECK(parse_source_address("0x21") == 0x21);
  CHECK(parse_source_address("0XfD") == 253);
  for (const char* bad : {"", "254", "0x", "-1", "21h", "0x1FF", "twelve", " 3"}) {
    INFO(bad);
    CHECK_THROWS_WITH(parse_source_address(bad), Catch::StartsWith("--source-address: expected a J1939 source address 0..253"));
  }
}

}  // namespace
}  // namespace wb
