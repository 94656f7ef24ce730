#include "can/j1939_catalog.hpp"

#include "core/error.hpp"
#include "core/units.hpp"

namespace wb {

namespace {

// J1939-71 valid ranges: a 1-byte field 0..250 (0xFA), a 2-byte field 0..64255 (0xFAFF).
constexpr double kByteValidMax = 250.0;
constexpr double kWordValidMax = 64255.0;
constexpr double kPercentOffset = -125.0;  // SPN 513, 514: 1 %/bit, −125 % offset
constexpr double kGearOffset = -125.0;     // SPN 523: 1 gear/bit, −125 offset
constexpr double kEngineSpeedFactor = 0.125;         // SPN 190 [rpm/bit]
constexpr double kWheelSpeedFactor = 1.0 / 256.0;    // SPN 84 [km/h per bit]
constexpr double kPedalFactor = 0.4;                 // SPN 91 [%/bit]
constexpr std::array<std::string_view, 2> kPedalStates = {"Released", "Depressed"};

const std::array<MessageSpec, kMessageCount> kMessages = {{
    {"EEC1", "eec1", "Electronic Engine Controller 1", 61444, 3, 0x00, "Engine", 0.020, 2,
     {{{"ActualEnginePercentTorque", 513, 16, 8, 1.0, kPercentOffset, kPercentOffset,
        kPercentOffset + kByteValidMax, "%", SignalId::kActualEngineTorque, kPercent, {}},
       {"EngineSpeed", 190, 24, 16, kEngineSpeedFactor, 0.0, 0.0,
        kEngineSpeedFactor * kWordValidMax, "rpm", SignalId::kEngineSpeed, kRpmToRadPerS, {}}}}},
    {"EEC2", "eec2", "Electronic Engine Controller 2", 61443, 3, 0x00, "Engine", 0.050, 1,
     {{{"AccelPedalPos1", 91, 8, 8, kPedalFactor, 0.0, 0.0, kPedalFactor * kByteValidMax, "%",
        SignalId::kAcceleratorPedal, kPercent, {}}}}},
    {"EEC3", "eec3", "Electronic Engine Controller 3", 65247, 6, 0x00, "Engine", 0.250, 1,
     {{{"NominalFrictionPercentTorque", 514, 0, 8, 1.0, kPercentOffset, kPercentOffset,
        kPercentOffset + kByteValidMax, "%", SignalId::kNominalFrictionTorque, kPercent, {}}}}},
    {"CCVS1", "ccvs1", "Cruise Control/Vehicle Speed 1", 65265, 6, 0x00, "Engine", 0.100, 3,
     {{{"WheelBasedVehicleSpeed", 84, 8, 16, kWheelSpeedFactor, 0.0, 0.0,
        kWheelSpeedFactor * kWordValidMax, "km/h", SignalId::kWheelSpeed, kKmhToMps, {}},
       {"BrakeSwitch", 597, 28, 2, 1.0, 0.0, 0.0, 1.0, "", SignalId::kBrakeSwitch, 1.0,
        kPedalStates},
       {"ClutchSwitch", 598, 30, 2, 1.0, 0.0, 0.0, 1.0, "", SignalId::kClutchSwitch, 1.0,
        kPedalStates}}}},
    {"ETC2", "etc2", "Electronic Transmission Controller 2", 61445, 6, 0x03, "Transmission", 0.100,
     1,
     {{{"TransCurrentGear", 523, 24, 8, 1.0, kGearOffset, kGearOffset,
        kGearOffset + kByteValidMax, "", SignalId::kCurrentGear, 1.0, {}}}}},
}};

constexpr std::uint32_t kPgnMask = 0x3FFFF;          // EDP, DP, PF, PS
constexpr std::uint32_t kPdu1PgnMask = 0x3FF00;      // PDU1: PS is a destination address
constexpr std::uint32_t kPdu2FirstPf = 240;

}  // namespace

const std::array<MessageSpec, kMessageCount>& j1939_messages() { return kMessages; }

const MessageSpec& j1939_message(MessageIndex index) {
  WB_CHECK(index < MessageIndex::kCount, "message index out of range");
  return kMessages[static_cast<std::size_t>(index)];
}

std::uint32_t j1939_can_id(const MessageSpec& message) {
  WB_CHECK((message.pgn >> 8 & 0xFF) >= kPdu2FirstPf, "catalog PGNs are PDU2");
  return std::uint32_t{message.priority} << 26 | message.pgn << 8 | message.source_address;
}

std::uint32_t pgn_of_can_id(std::uint32_t can_id) {
  const std::uint32_t pgn = can_id >> 8 & kPgnMask;
  const std::uint32_t pf = pgn >> 8 & 0xFF;
  return pf < kPdu2FirstPf ? pgn & kPdu1PgnMask : pgn;
}

std::size_t find_message(std::uint32_t pgn) {
  std::size_t i = 0;
  while (i < kMessageCount && kMessages[i].pgn != pgn) ++i;
  return i;
}

}  // namespace wb
