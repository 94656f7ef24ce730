#include "can/dbc_reader.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <sstream>

#include "can/dbc_writer.hpp"
#include "can/j1939_codec.hpp"
#include "core/error.hpp"

namespace wb {
namespace {

// The hand-written DBC of the fuzz corpus: Intel and Motorola, signed, multiplexed, float and
// double, value tables, an extended id, comments with quotes over several lines.
const MessageCatalog& sample() {
  static const MessageCatalog catalog = read_dbc_file(WB_SAMPLE_DBC);
  return catalog;
}

const MessageSpec& message(const MessageCatalog& catalog, const std::string& name) {
  for (const MessageSpec& m : catalog.messages()) {
    if (m.name == name) return m;
  }
  FAIL("no message " << name);
  throw;
}

const SignalSpec& signal(const MessageSpec& m, const std::string& name) {
  for (const SignalSpec& s : m.signals) {
    if (s.name == name) return s;
  }
  FAIL("no signal " << name);
  throw;
}

double decode(const SignalSpec& s, const std::array<std::uint8_t, 8>& data) { return decode_raw(s, unpack_signal(data, s)); }

// The message of a DBC read from text, or its error message.
std::string error_of(const std::string& dbc) {
  std::istringstream in(dbc);
  try {
    read_dbc(in, "t.dbc");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST_CASE("a user's DBC: messages, ids, byte orders, signs, multiplexing, value tables, floats", "[can][dbc_reader]") {
  const MessageCatalog& c = sample();
  CHECK(c.name() == "test catalog");  // the VERSION string
  CHECK_FALSE(c.j1939());
  REQUIRE(c.messages().size() == 4);  // VECTOR__INDEPENDENT_SIG_MSG left out

  const MessageSpec& engine = message(c, "ENGINE");
  CHECK(engine.can_id == 100);
  CHECK_FALSE(engine.extended);
  CHECK(engine.size_bytes == 8);
  CHECK(engine.transmitter == "ECU1");
  CHECK(engine.description == "Engine message, \"quoted\"");
  CHECK(engine.period_s == Approx(0.020));  // BA_ GenMsgCycleTime 20
  const SignalSpec& speed = signal(engine, "Speed");
  CHECK(speed.start_bit == 0);
  CHECK(speed.bit_length == 16);
  CHECK(speed.byte_order == ByteOrder::kIntel);
  CHECK(speed.factor == 0.125);
  CHECK(speed.max == 8191.875);
  CHECK(speed.unit == "rpm");
  CHECK(speed.coding == SignalCoding::kPlain);
  CHECK(speed.receivers == std::vector<std::string>{"ECU2"});
  const SignalSpec& temp = signal(engine, "Temp");
  CHECK(temp.is_signed);
  CHECK(temp.offset == -40.0);
  CHECK(temp.receivers == std::vector<std::string>{"ECU2", "ECU3"});
  CHECK(temp.value_names == std::map<std::int64_t, std::string>{{-10, "Cold, very"}});
  const SignalSpec& pressure = signal(engine, "Pressure");
  CHECK(pressure.byte_order == ByteOrder::kMotorola);
  CHECK(pressure.start_bit == 31);  // the MSB, byte 3 bit 7
  CHECK(pressure.receivers.empty());  // Vector__XXX
  CHECK(signal(engine, "Torque").is_signed);

  const MessageSpec& mux = message(c, "MUX");
  CHECK(mux.extended);
  CHECK(mux.can_id == 0x18FEF1FEu);  // 2566844926 without bit 31
  CHECK(mux.period_s == Approx(0.100));  // BA_DEF_DEF_ GenMsgCycleTime 100
  CHECK(signal(mux, "Mode").multiplexing == Multiplexing::kMultiplexor);
  CHECK(signal(mux, "Mode").value_names.at(2) == "ModeB");
  CHECK(signal(mux, "ValueA").multiplexing == Multiplexing::kMultiplexed);
  CHECK(signal(mux, "ValueA").multiplexer_value == 1);
  CHECK(signal(mux, "ValueB").multiplexer_value == 2);
  CHECK(signal(mux, "Gear").multiplexing == Multiplexing::kNone);

  CHECK(signal(message(c, "FLOATS"), "Ratio").value_type == ValueType::kFloat32);
  CHECK(message(c, "FLOATS").size_bytes == 4);
  CHECK(signal(message(c, "DOUBLES"), "Precise").value_type == ValueType::kFloat64);
  CHECK(c.find(0x18FEF1FEu, true) == 1);
  CHECK(c.find(0x18FEF1FEu, false) == MessageCatalog::kNone);
}

TEST_CASE("signals of a user's DBC decode known frames to known values", "[can][dbc_reader]") {
  const MessageSpec& engine = message(sample(), "ENGINE");
  // Speed: raw 0x1F40 = 8000 × 0.125 = 1000 rpm. Temp: 0xF6 = −10, −10 − 40 = −50 degC.
  // Pressure (Motorola, MSB byte 3 bit 7, 12 bits): 0xAB then the high nibble 0xC of byte 4:
  // 0xABC = 2748 × 0.5 = 1374 kPa. Torque (Motorola, signed, bytes 5–6): 0xFF38 = −200 × 0.1 = −20 Nm.
  const std::array<std::uint8_t, 8> data{0x40, 0x1F, 0xF6, 0xAB, 0xC0, 0xFF, 0x38, 0x00};
  CHECK(decode(signal(engine, "Speed"), data) == 1000.0);
  CHECK(decode(signal(engine, "Temp"), data) == -50.0);
  CHECK(decode(signal(engine, "Pressure"), data) == 1374.0);
  CHECK(decode(signal(engine, "Torque"), data) == Approx(-20.0));

  const MessageSpec& mux = message(sample(), "MUX");
  // Mode 1: ValueA = 0x1234 = 4660 × 0.01 = 46.6 V; Gear = low nibble of byte 3 = 5.
  CHECK(decode(signal(mux, "ValueA"), {0x01, 0x34, 0x12, 0x05}) == Approx(46.6));
  CHECK(decode(signal(mux, "Gear"), {0x01, 0x34, 0x12, 0x05}) == 5.0);
  CHECK(decode(signal(mux, "ValueB"), {0x02, 0xFF, 0xFF}) == -1.0);  // signed 0xFFFF

  // 1.5f is 0x3FC00000, little-endian in bytes 0–3; 2.5 is 0x4004000000000000, physical 1 + 2 × 2.5.
  CHECK(decode(signal(message(sample(), "FLOATS"), "Ratio"), {0x00, 0x00, 0xC0, 0x3F}) == 1.5);
  CHECK(decode(signal(message(sample(), "DOUBLES"), "Precise"), {0, 0, 0, 0, 0, 0, 0x04, 0x40}) == 6.0);
}

TEST_CASE("Motorola fields pack and unpack with the DBC start-bit convention", "[can][codec]") {
  std::array<std::uint8_t, 8> data{};
  pack_bits_motorola(data, /* msb_bit = */ 31, /* bit_length = */ 12, 0xABC);
  CHECK(data == std::array<std::uint8_t, 8>{0, 0, 0, 0xAB, 0xC0, 0, 0, 0});
  pack_bits_motorola(data, /* msb_bit = */ 3, /* bit_length = */ 4, 0x9);  // byte 0 bits 3..0
  CHECK(data[0] == 0x09);
  CHECK(unpack_bits_motorola(data, 31, 12) == 0xABCu);
  CHECK(unpack_bits_motorola(data, 7, 64) == 0x090000ABC0000000u);  // the whole payload, big-endian
  CHECK(sign_extend(0xFF38, 16) == -200);
  CHECK(sign_extend(0x7F, 8) == 127);
  CHECK(sign_extend(0x8000000000000000u, 64) == INT64_MIN);

  SignalSpec wide;
  wide.byte_order = ByteOrder::kMotorola;
  wide.start_bit = 7;
  wide.bit_length = 64;
  CHECK(field_fits(wide, 8));
  CHECK_FALSE(field_fits(wide, 7));
  wide.start_bit = 15;  // byte 1's MSB: 64 bits would run past byte 7
  CHECK_FALSE(field_fits(wide, 8));
}

TEST_CASE("plain, float and double fields round-trip through encode_raw and pack_signal", "[can][codec]") {
  const MessageCatalog& c = sample();
  const struct {
    const char* message;
    const char* signal;
    double physical;
  } cases[] = {{"ENGINE", "Pressure", 1374.0}, {"ENGINE", "Torque", -20.0}, {"MUX", "ValueB", -1.0},
               {"FLOATS", "Ratio", 1.5},       {"DOUBLES", "Precise", 6.0}};
  for (const auto& k : cases) {
    INFO(k.message << "." << k.signal);
    const SignalSpec& s = signal(message(c, k.message), k.signal);
    std::array<std::uint8_t, 8> data{};
    pack_signal(data, s, encode_raw(s, k.physical));
    CHECK(decode(s, data) == Approx(k.physical));
  }
}

// Shipped catalogs written as DBC and read back: the same messages and signals.
// Catalog b, read from what write_dbc wrote of a, holds a's messages and signals.
void check_same_catalog(const MessageCatalog& a, const MessageCatalog& b, bool value_names) {
  CHECK(b.j1939() == a.j1939());
  REQUIRE(b.messages().size() == a.messages().size());
  for (std::size_t i = 0; i < a.messages().size(); ++i) {
    const MessageSpec& m = a.messages()[i];
    const MessageSpec& n = b.messages()[i];
    INFO(m.name);
    CHECK(n.name == m.name);
    CHECK(n.key == m.key);
    CHECK(n.can_id == m.can_id);
    CHECK(n.extended == m.extended);
    CHECK(n.pgn == m.pgn);
    CHECK(n.transmitter == m.transmitter);
    CHECK(n.size_bytes == m.size_bytes);
    CHECK(n.period_s == Approx(m.period_s));
    REQUIRE(n.signals.size() == m.signals.size());
    for (std::size_t j = 0; j < m.signals.size(); ++j) {
      const SignalSpec& x = m.signals[j];
      const SignalSpec& y = n.signals[j];
      INFO(x.name);
      CHECK(y.name == x.name);
      CHECK(y.start_bit == x.start_bit);
      CHECK(y.bit_length == x.bit_length);
      CHECK(y.byte_order == x.byte_order);
      CHECK(y.value_type == x.value_type);
      CHECK(y.multiplexing == x.multiplexing);
      CHECK(y.multiplexer_value == x.multiplexer_value);
      CHECK(y.factor == x.factor);
      CHECK(y.offset == x.offset);
      CHECK(y.min == x.min);
      CHECK(y.max == x.max);
      CHECK(y.unit == x.unit);
      CHECK(y.is_signed == x.is_signed);
      CHECK(y.coding == x.coding);
      CHECK(y.spn == x.spn);
      CHECK(y.receivers == x.receivers);
      if (value_names) CHECK(y.value_names == x.value_names);
    }
  }
}

MessageCatalog written_and_read(const MessageCatalog& catalog) {
  std::stringstream dbc;
  write_dbc(dbc, catalog);
  return read_dbc(dbc, "written.dbc");
}

TEST_CASE("write_dbc then read_dbc gives back every shipped catalog", "[can][dbc_reader]") {
  for (const std::string name : {"j1939_truck", "j1939_truck_gnss", "shuttle_ev"}) {
    INFO(name);
    const MessageCatalog& shipped = message_catalog(name);
    const MessageCatalog read = written_and_read(shipped);
    CHECK(read.name() == "weighbridge " + name);
    check_same_catalog(shipped, read, false);  // the states and J1939 codes come back as VAL_ names
  }
}

TEST_CASE("a user's DBC written and read again is the same: byte orders, multiplexing, floats, value names",
          "[can][dbc_reader]") {
  const MessageCatalog once = written_and_read(sample());
  check_same_catalog(sample(), once, true);
  check_same_catalog(once, written_and_read(once), true);
}

TEST_CASE("a J1939 DBC matches by PGN and decodes not-available as NaN", "[can][dbc_reader]") {
  std::stringstream dbc;
  write_dbc(dbc, message_catalog("j1939_truck"));
  const MessageCatalog c = read_dbc(dbc, "truck.dbc");
  const std::size_t eec1 = c.find(0x0CF00421u, true);  // EEC1 from SA 0x21
  REQUIRE(eec1 != MessageCatalog::kNone);
  const SignalSpec& speed = signal(c.messages()[eec1], "EngineSpeed");
  CHECK(std::isnan(decode(speed, {0, 0, 0, 0xFF, 0xFF})));          // 0xFFFF not available
  CHECK(decode(speed, {0, 0, 0, 0x40, 0x1F}) == 1000.0);             // 8000 × 0.125 rpm
  CHECK(signal(c.messages()[eec1], "EngineSpeed").value_names.at(0xFFFF) == "NotAvailable");

  // PDU1 (PF < 240): the destination byte is not part of the PGN. TSC1 is PGN 0.
  std::istringstream pdu1("BA_DEF_ \"ProtocolType\" STRING ;\nBO_ 2348810240 TSC1: 8 Brakes\n"
                          " SG_ RequestedSpeed : 8|16@1+ (0.125,0) [0|8031.875] \"rpm\" Vector__XXX\n"
                          " SG_ Override : 0|2@1+ (1,0) [0|3] \"\" Vector__XXX\n BA_ \"ProtocolType\" \"J1939\";\n");
  const MessageCatalog tsc1 = read_dbc(pdu1, "tsc1.dbc");
  CHECK(tsc1.name() == "tsc1");  // no VERSION: the file's stem
  CHECK(tsc1.j1939());
  CHECK(tsc1.messages()[0].pgn == 0u);
  CHECK(tsc1.find(0x0C000527u, true) == 0);  // to SA 0x05 from 0x27
  CHECK(tsc1.messages()[0].signals[1].coding == SignalCoding::kJ1939);  // a 2-bit state
}

TEST_CASE("DBC syntax errors name their line and column and what was found", "[can][dbc_reader]") {
  const std::string head = "VERSION \"\"\n\nBO_ 100 M: 8 ECU\n";  // the signal lines below are line 4
  const struct {
    std::string text;
    std::string message;
  } cases[] = {
      {"BO_ 100 M 8 ECU\n", "t.dbc:1:11: expected ':', found '8'"},
      {head + " SG_ S : 0|8@2+ (1,0) [0|1] \"\" X\n", "t.dbc:4:14: expected a byte order, 1 (Intel) or 0 (Motorola), found '2'"},
      {head + " SG_ S : 0|8@1* (1,0) [0|1] \"\" X\n", "t.dbc:4:15: expected '+' (unsigned) or '-' (signed), found '*'"},
      {head + " SG_ S : 0|8@1+ (1;0) [0|1] \"\" X\n", "t.dbc:4:19: expected ',', found ';'"},
      {head + " SG_ S : 0|0@1+ (1,0) [0|1] \"\" X\n", "t.dbc:4:12: expected a bit length 1..64, found '0'"},
      {head + " SG_ S : 0|65@1+ (1,0) [0|1] \"\" X\n", "t.dbc:4:12: expected a bit length 1..64, found '65'"},
      {head + " SG_ S : 60|8@1+ (1,0) [0|1] \"\" X\n", "t.dbc:4:10: signal 'S': bits 60|8@1 lie outside message 'M''s 8 bytes"},
      {head + " SG_ S : 0|8@1+ (0,0) [0|1] \"\" X\n", "t.dbc:4:18: signal 'S': a factor of 0"},
      {head + " SG_ S : 0|8@1+ (1,0) [0|1] \"\" X\n SG_ S : 8|8@1+ (1,0) [0|1] \"\" X\n",
       "t.dbc:5:6: signal 'S' appears twice in message 'M'"},
      {head + "BO_ 100 N: 8 ECU\n", "t.dbc:4:5: duplicate message identifier 100: message 'N' and message 'M'"},
      {head + " SG_ S m1M : 0|8@1+ (1,0) [0|1] \"\" X\n", "t.dbc:4:8: signal 'S': extended multiplexing ('m1M'"},
      {head + " SG_ S x1 : 0|8@1+ (1,0) [0|1] \"\" X\n", "t.dbc:4:8: expected ':' or a multiplexer indicator (M or m<n>), found 'x1'"},
      {head + " SG_ S m1 : 0|8@1+ (1,0) [0|1] \"\" X\n", "t.dbc:3:1: message 'M' has multiplexed signals (m<n>) but no multiplexor (M)"},
      {"BO_ 2048 M: 8 ECU\n", "t.dbc:1:5: message 'M': identifier 2048 is above 0x7FF"},
      {"BO_ 100 M: 12 ECU\n", "t.dbc:1:1: message 'M' is longer than 8 bytes, which only a J1939 DBC's transport protocol carries"},
      {"BO_ 100 M: 2000 ECU\n", "t.dbc:1:12: message 'M': length 2000 is neither a classic CAN DLC 0..8 nor a J1939 transport message"},
      {"CM_ \"never closed;\n\n", "t.dbc:1:5: expected '\"' closing this string, found the end of the file"},
      {head + "CM_ SG_ 100 S \"x\";\n", "t.dbc:4:13: message 'M' has no signal 'S'"},
      {"VAL_ 7 S 1 \"a\" ;\n", "t.dbc:1:6: no message has identifier 7"},
      {head + " SG_ S : 0|8@1+ (1,0) [0|1] \"\" X\nSIG_VALTYPE_ 100 S : 1;\n", "t.dbc:5:22: signal 'S': a float32 is 32 bits, not 8"},
      {"BA_ \"GenMsgCycleTime\" BO_ 100 20\n", "t.dbc:1:27: no message has identifier 100"},
      {"FROB_ 1;\n", "t.dbc:1:1: expected a DBC keyword (BO_, SG_, CM_, BA_, VAL_, ...), found 'FROB_'"},
      {" SG_ S : 0|8@1+ (1,0) [0|1] \"\" X\n", "t.dbc:1:2: expected a BO_ line before this SG_ line"},
      {"BO_ 100 M: 8 ECU\nBA_ \"X\" BO_ 100 1\n", "t.dbc:3:1: expected ';', found the end of the file"},
      {std::string("VERSION \"\"\n\x01\xff"), "t.dbc:2:1: expected a DBC keyword (BO_, SG_, CM_, BA_, VAL_, ...), found '\\x01'"},
  };
  for (const auto& k : cases) {
    INFO(k.text);
    CHECK_THAT(error_of(k.text), Catch::StartsWith(k.message));
  }
}

TEST_CASE("a DBC that cannot be opened is an input error", "[can][dbc_reader]") {
  CHECK_THROWS_WITH(read_dbc_file("/nonexistent/x.dbc"), "cannot open the DBC file '/nonexistent/x.dbc'");
  CHECK_THROWS_AS(read_dbc_file("/"), InputError);
}

}  // namespace
}  // namespace wb
