#include "can/message_catalog.hpp"

#include <catch2/catch.hpp>

#include <set>
#include <vector>

#include "can/j1939_codec.hpp"
#include "core/error.hpp"

namespace wb {
namespace {

const MessageCatalog& j1939() { return message_catalog("j1939_truck"); }
const MessageCatalog& shuttle() { return message_catalog("shuttle_ev"); }

std::uint32_t id_of(const MessageCatalog& c, const std::string& key) { return c.messages()[c.find_key(key)].can_id; }

TEST_CASE("J1939 catalog CAN ids are prio<<26 | PGN<<8 | SA", "[can][catalog]") {
  CHECK(id_of(j1939(), "eec1") == 0x0CF00400u);
  CHECK(id_of(j1939(), "eec2") == 0x0CF00300u);
  CHECK(id_of(j1939(), "eec3") == 0x18FEDF00u);
  CHECK(id_of(j1939(), "ccvs1") == 0x18FEF100u);
  CHECK(id_of(j1939(), "etc2") == 0x18F00503u);
}

TEST_CASE("PGN of an id: PDU2 keeps PS, PDU1 masks the destination address", "[can][catalog]") {
  CHECK(pgn_of_can_id(0x18FEF131u) == 65265u);  // CCVS1 from SA 0x31
  CHECK(pgn_of_can_id(0x0CF00400u) == 61444u);
  CHECK(pgn_of_can_id(0x18EA00FEu) == 0xEA00u);  // request (PDU1) to DA 0x00
  CHECK(pgn_of_can_id(0x18EAFFFEu) == 0xEA00u);  // the same request, global
  CHECK(pgn_of_can_id(0x0C000003u) == 0u);       // TSC1 to the engine
}

TEST_CASE("a J1939 catalog finds messages by PGN from any sender, a proprietary one by its exact id", "[can][catalog]") {
  CHECK(j1939().find(0x18FEF131u, true) == j1939().find_key("ccvs1"));  // CCVS1 from SA 0x31
  CHECK(j1939().find(0x18F00010u, true) == MessageCatalog::kNone);      // ERC1 is not in the catalog
  CHECK(j1939().find(0x0CF00400u, false) == MessageCatalog::kNone);     // an 11-bit frame is not J1939
  CHECK(shuttle().find(0x110u, false) == shuttle().find_key("inv1"));
  CHECK(shuttle().find(0x110u, true) == MessageCatalog::kNone);
  CHECK(shuttle().find(0x111u, false) == MessageCatalog::kNone);
}

TEST_CASE("an unknown catalog is named with the known ones", "[can][catalog]") {
  CHECK_THROWS_WITH(message_catalog("can_fd"), Catch::Contains("unknown message catalog 'can_fd'") &&
                                                   Catch::Contains("j1939_truck, j1939_truck_gnss, shuttle_ev"));
}

TEST_CASE("every catalog's signals are consistent with their raw fields", "[can][catalog]") {
  for (const std::string& name : catalog_names()) {
    const MessageCatalog& catalog = message_catalog(name);
    std::set<std::string> carried;
    for (const MessageSpec& message : catalog.messages()) {
      std::vector<bool> used_bits(8 * message.size_bytes, false);
      CHECK((message.size_bytes == 8 || (catalog.j1939() && message.size_bytes > 8)));  // longer only by BAM
      for (const SignalSpec& s : message.signals) {
        INFO(name << ": " << message.name << "." << s.name);
        REQUIRE(static_cast<std::size_t>(s.start_bit + s.bit_length) <= 8 * message.size_bytes);
        for (int b = s.start_bit; b < s.start_bit + s.bit_length; ++b) {
          CHECK_FALSE(used_bits[static_cast<std::size_t>(b)]);  // no two signals share a bit
          used_bits[static_cast<std::size_t>(b)] = true;
        }
        if (s.coding == SignalCoding::kJ1939) {
          CHECK(s.min == Approx(s.offset));
          CHECK(s.max == Approx(s.offset + s.factor * static_cast<double>(raw_valid_max(s.bit_length))));
        } else {
          // The whole field: [−2^(n−1), 2^(n−1) − 1] or [0, 2^n − 1] steps.
          const double steps = static_cast<double>(std::uint64_t{1} << (s.is_signed ? s.bit_length - 1 : s.bit_length));
          CHECK(s.max == Approx((steps - 1.0) * s.factor));
          CHECK(s.min == Approx(s.is_signed ? -steps * s.factor : 0.0));
        }
        CHECK(s.to_si > 0.0);
        if (s.signal.empty()) {  // a field no signal reads: always not available
          CHECK(s.index == SignalSet::kAbsent);
          continue;
        }
        CHECK(carried.insert(s.signal).second);  // each signal carried once
        CHECK(s.index == catalog.signals().find({s.signal, s.signal_unit}));
      }
    }
  }
}

TEST_CASE("the shuttle catalog carries the thesis' signals at its rates", "[can][catalog]") {
  // [Shuttle 2024] Table 2.4: motor torque 10 ms, wheel-based speed 20 ms, vehicle speed and
  // longitudinal acceleration 100 ms; all 11-bit.
  const auto period = [](SignalName signal) {
    for (const MessageSpec& m : shuttle().messages()) {
      for (const SignalSpec& s : m.signals) {
        if (s.signal == signal.name) return m.period_s;
      }
    }
    return 0.0;
  };
  CHECK(period(bus_signal::kMotorTorque) == 0.010);
  CHECK(period(bus_signal::kWheelSpeed) == 0.020);
  CHECK(period(bus_signal::kVehicleSpeed) == 0.100);
  CHECK(period(bus_signal::kLongitudinalAccel) == 0.100);
  for (const MessageSpec& m : shuttle().messages()) CHECK_FALSE(m.extended);
  CHECK(shuttle().feeding(bus_signal::kActualEngineTorque) == nullptr);
  CHECK(j1939().feeding(bus_signal::kMotorTorque) == nullptr);
}

}  // namespace
}  // namespace wb
