#include "can/j1939_catalog.hpp"

#include <catch2/catch.hpp>

#include <array>

#include "can/j1939_codec.hpp"

namespace wb {
namespace {

TEST_CASE("catalog CAN ids are prio<<26 | PGN<<8 | SA", "[can][catalog]") {
  CHECK(j1939_can_id(j1939_message(MessageIndex::kEec1)) == 0x0CF00400u);
  CHECK(j1939_can_id(j1939_message(MessageIndex::kEec2)) == 0x0CF00300u);
  CHECK(j1939_can_id(j1939_message(MessageIndex::kEec3)) == 0x18FEDF00u);
  CHECK(j1939_can_id(j1939_message(MessageIndex::kCcvs1)) == 0x18FEF100u);
  CHECK(j1939_can_id(j1939_message(MessageIndex::kEtc2)) == 0x18F00503u);
}

TEST_CASE("PGN of an id: PDU2 keeps PS, PDU1 masks the destination address", "[can][catalog]") {
  CHECK(pgn_of_can_id(0x18FEF131u) == 65265u);  // CCVS1 from SA 0x31
  CHECK(pgn_of_can_id(0x0CF00400u) == 61444u);
  CHECK(pgn_of_can_id(0x18EA00FEu) == 0xEA00u);  // request (PDU1) to DA 0x00
  CHECK(pgn_of_can_id(0x18EAFFFEu) == 0xEA00u);  // the same request, global
  CHECK(pgn_of_can_id(0x0C000003u) == 0u);       // TSC1 to the engine
}

TEST_CASE("find_message looks messages up by PGN", "[can][catalog]") {
  for (std::size_t i = 0; i < kMessageCount; ++i) CHECK(find_message(j1939_messages()[i].pgn) == i);
  CHECK(find_message(61441u) == kMessageCount);  // EBC1 is not in the catalog
}

TEST_CASE("catalog signals are consistent with their raw fields", "[can][catalog]") {
  std::array<int, kSignalCount> carried{};
  for (const MessageSpec& message : j1939_messages()) {
    std::uint64_t used_bits = 0;
    REQUIRE(message.signal_count <= kMaxSignalsPerMessage);
    for (std::size_t i = 0; i < message.signal_count; ++i) {
      const SignalSpec& s = message.signals[i];
      INFO(message.name << "." << s.name);
      REQUIRE(s.start_bit + s.bit_length <= 64);
      const std::uint64_t mask = ((std::uint64_t{1} << s.bit_length) - 1) << s.start_bit;
      CHECK((used_bits & mask) == 0);  // no two signals share a bit
      used_bits |= mask;
      CHECK(s.min == Approx(s.offset));
      CHECK(s.max == Approx(s.offset + s.factor * static_cast<double>(raw_valid_max(s.bit_length))));
      CHECK(s.to_si > 0.0);
      ++carried[static_cast<std::size_t>(s.id)];
    }
  }
  for (const int n : carried) CHECK(n == 1);  // every SignalId is carried exactly once
}

}  // namespace
}  // namespace wb
