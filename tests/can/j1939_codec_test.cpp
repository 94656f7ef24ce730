#include "can/j1939_codec.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include "can/message_catalog.hpp"

namespace wb {
namespace {

// Every signal of every catalog, or of one coding.
template <typename F>
void for_each_signal(F f, const SignalCoding* only = nullptr) {
  for (const std::string& name : catalog_names()) {
    for (const MessageSpec& message : message_catalog(name).messages()) {
      for (const SignalSpec& s : message.signals) {
        if (!only || s.coding == *only) f(message, s);
      }
    }
  }
}

constexpr SignalCoding kJ1939 = SignalCoding::kJ1939;
constexpr SignalCoding kPlain = SignalCoding::kPlain;

const SignalSpec& engine_speed() { return *message_catalog("j1939_truck").feeding(bus_signal::kEngineSpeed); }

TEST_CASE("J1939-71 raw codes by field length", "[can][codec]") {
  CHECK(raw_valid_max(/* bit_length = */ 8) == 0xFAu);
  CHECK(raw_valid_max(/* bit_length = */ 16) == 0xFAFFu);
  CHECK(raw_valid_max(/* bit_length = */ 2) == 1u);
  CHECK(raw_error(/* bit_length = */ 8) == 0xFEu);
  CHECK(raw_error(/* bit_length = */ 16) == 0xFEFFu);
  CHECK(raw_error(/* bit_length = */ 2) == 2u);
  CHECK(raw_not_available(/* bit_length = */ 16) == 0xFFFFu);
  CHECK(raw_not_available(/* bit_length = */ 2) == 3u);
}

TEST_CASE("every signal round-trips within half its resolution", "[can][codec]") {
  for_each_signal([](const MessageSpec& message, const SignalSpec& s) {
    const double span = s.max - s.min;
    for (const double physical : {s.min, s.max, s.min + 0.5 * span, s.min + 0.37 * span}) {
      INFO(message.name << "." << s.name << " at " << physical);  // 0.37 of 100 % is a half step
      const std::uint64_t raw = encode_raw(s, physical);
      if (s.coding == kJ1939) CHECK(raw <= raw_valid_max(s.bit_length));
      // Half a step, and the rounding of a double as large as the field's ends (VP's 1e-7 deg
      // steps on a ±210 deg offset: 1e-14 deg).
      const double rounding = 1e-13 * std::max(std::abs(s.min), std::abs(s.max));
      CHECK(std::abs(decode_raw(s, raw) - physical) <= 0.5 * s.factor * (1.0 + 1e-9) + rounding);
    }
  });
}

TEST_CASE("plain signed fields are two's complement", "[can][codec]") {
  const SignalSpec& torque = *message_catalog("shuttle_ev").feeding(bus_signal::kMotorTorque);  // 16 bits, 0.1 N·m
  CHECK(encode_raw(torque, -0.1) == 0xFFFFu);
  CHECK(encode_raw(torque, -3276.8) == 0x8000u);
  CHECK(encode_raw(torque, 3276.7) == 0x7FFFu);
  CHECK(decode_raw(torque, 0xFFFFu) == Approx(-0.1));
  CHECK(decode_raw(torque, 0x8000u) == Approx(-3276.8));
  CHECK(decode_raw(torque, 0x0001u) == Approx(0.1));
  CHECK(decode_raw(torque, encode_raw(torque, -123.44)) == Approx(-123.4));
}

TEST_CASE("values out of range saturate to the limits", "[can][codec]") {
  for_each_signal([](const MessageSpec& message, const SignalSpec& s) {
    INFO(message.name << "." << s.name);
    const double span = s.max - s.min;
    CHECK(decode_raw(s, encode_raw(s, s.max + 0.1 * span)) == Approx(s.max));
    CHECK(decode_raw(s, encode_raw(s, s.min - 0.1 * span)) == Approx(s.min));
    CHECK(decode_raw(s, encode_raw(s, HUGE_VAL)) == Approx(s.max));
    CHECK(decode_raw(s, encode_raw(s, -HUGE_VAL)) == Approx(s.min));
  });
  for_each_signal([](const MessageSpec&, const SignalSpec& s) { CHECK(encode_raw(s, HUGE_VAL) == raw_valid_max(s.bit_length)); }, &kJ1939);
  (void)kPlain;
}

TEST_CASE("NaN encodes as not available, error and not-available codes decode as NaN",
          "[can][codec]") {
  for_each_signal([](const MessageSpec& message, const SignalSpec& s) {
    INFO(message.name << "." << s.name);
    CHECK(encode_raw(s, std::nan("")) == raw_not_available(s.bit_length));
    CHECK(std::isnan(decode_raw(s, raw_not_available(s.bit_length))));
    CHECK(std::isnan(decode_raw(s, raw_error(s.bit_length))));
    CHECK(std::isnan(decode_raw(s, raw_valid_max(s.bit_length) + 1)));  // reserved
  }, &kJ1939);
  const SignalSpec& speed = engine_speed();
  CHECK(std::isnan(decode_raw(speed, 0xFE12u)));  // any 0xFExx is an error
  CHECK(std::isnan(decode_raw(speed, 0xFF00u)));  // any 0xFFxx is not available
}

TEST_CASE("golden frame: EEC1 engine speed 2.5 rpm is bytes 4-5 = 14 00", "[can][codec]") {
  const SignalSpec& speed = engine_speed();
  REQUIRE(speed.name == "EngineSpeed");
  std::array<std::uint8_t, 8> data{};
  pack_bits(data, speed.start_bit, speed.bit_length, encode_raw(speed, 2.5));
  // 0000001400000000, the cantools/dbc-codegen golden frame of J1939-71 SPN 190
  CHECK(data == std::array<std::uint8_t, 8>{0x00, 0x00, 0x00, 0x14, 0x00, 0x00, 0x00, 0x00});
}

TEST_CASE("Intel bit packing keeps neighbouring bits", "[can][codec]") {
  std::array<std::uint8_t, 8> data;
  data.fill(0xFF);
  pack_bits(data, /* start_bit = */ 28, /* bit_length = */ 2, /* raw = */ 1);
  CHECK(data[3] == 0xDF);  // bits 5-6 of byte 4 = 01: 1101 1111
  CHECK(unpack_bits(data, /* start_bit = */ 28, /* bit_length = */ 2) == 1u);
  CHECK(unpack_bits(data, /* start_bit = */ 30, /* bit_length = */ 2) == 3u);
  pack_bits(data, /* start_bit = */ 8, /* bit_length = */ 16, /* raw = */ 0x1234);
  CHECK(data[1] == 0x34);
  CHECK(data[2] == 0x12);
  CHECK(unpack_bits(data, /* start_bit = */ 8, /* bit_length = */ 16) == 0x1234u);
  CHECK(data[0] == 0xFF);
  CHECK(data[4] == 0xFF);
}

}  // namespace
}  // namespace wb

namespace wb {

TEST_CASE("J1939 32-bit fields: valid max 0xFAFFFFFF, encode and decode all 32 bits (VP latitude)", "[can][codec]") {
  CHECK(raw_valid_max(/* bit_length = */ 32) == 0xFAFFFFFFu);
  CHECK(raw_error(/* bit_length = */ 32) == 0xFEFFFFFFu);
  CHECK(raw_not_available(/* bit_length = */ 32) == 0xFFFFFFFFu);
  const SignalSpec& lat = *message_catalog("j1939_truck_gnss").feeding(bus_signal::kGnssLatitude);
  REQUIRE(lat.bit_length == 32);
  // 48.137° N: (48.137 + 210)/1e-7 = 2581370000, above 2³¹ (the top bit set).
  CHECK(encode_raw(lat, 48.137) == 2581370000u);
  CHECK(decode_raw(lat, 2581370000u) == Approx(48.137).margin(1e-9));
  CHECK(encode_raw(lat, -210.0) == 0u);
  CHECK(encode_raw(lat, 1000.0) == 0xFAFFFFFFu);  // saturated to the valid max
  CHECK(decode_raw(lat, 0xFAFFFFFFu) == Approx(211.1081215).margin(1e-9));
  CHECK(std::isnan(decode_raw(lat, 0xFB000000u)));
  CHECK(std::isnan(decode_raw(lat, 0xFFFFFFFFu)));
  CHECK(encode_raw(lat, std::nan("")) == 0xFFFFFFFFu);
  // Packed in bytes 5-8 (the longitude's place) and read back whole.
  std::array<std::uint8_t, 8> data{};
  data.fill(0xFF);
  pack_bits(data, 32, 32, 0xFAFFFFFEu);
  CHECK(unpack_bits(data, 32, 32) == 0xFAFFFFFEu);
  CHECK(unpack_bits(data, 0, 32) == 0xFFFFFFFFu);
  CHECK(data[4] == 0xFE);
  CHECK(data[7] == 0xFA);
}

}  // namespace wb
