#pragma once
/// @file
/// The J1939 messages and signals the simulated truck bus carries: one data table that the encoder
/// (J1939Bus), the decoder (J1939Decoder) and the DBC writer all read, so they cannot disagree.
///
/// Source: SAE J1939-71 ([J1939-71], docs/references.md); bytes there are 1-based, start bits here are 0-based Intel (LSB first), as in a DBC `SG_` line. A signal's raw
/// field holds (physical − offset) / factor; physical × to_si is the SI value a SignalSnapshot holds.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/signal_snapshot.hpp"

namespace wb {

/// One signal (SPN) inside a message.
struct SignalSpec {
  std::string_view name;     ///< DBC signal name, e.g. "EngineSpeed"
  int spn = 0;               ///< J1939 suspect parameter number
  int start_bit = 0;         ///< 0-based Intel start bit (LSB of the field), as in a DBC
  int bit_length = 0;        ///< field length [bits]: 2 (a state) or a multiple of 8
  double factor = 1.0;       ///< physical units per raw bit
  double offset = 0.0;       ///< physical value of raw 0
  double min = 0.0;          ///< smallest valid physical value
  double max = 0.0;          ///< largest valid physical value
  std::string_view unit;     ///< physical unit as the DBC shows it ("rpm", "km/h", "%", "")
  SignalId id = SignalId::kCount;  ///< the decoded signal it feeds
  double to_si = 1.0;        ///< SI value = physical × to_si (rpm → rad/s, km/h → m/s, % → fraction)
  std::array<std::string_view, 2> state_names{};  ///< names of states 0 and 1 for a 2-bit state
};

/// Most signals one catalog message carries.
inline constexpr std::size_t kMaxSignalsPerMessage = 3;

/// One parameter group (PG) and how it is sent.
struct MessageSpec {
  std::string_view name;         ///< DBC message name, e.g. "EEC1"
  std::string_view key;          ///< lower-case name used in option keys, e.g. "eec1"
  std::string_view description;  ///< full J1939 name, for DBC comments
  std::uint32_t pgn = 0;         ///< parameter group number
  std::uint8_t priority = 6;     ///< J1939 priority, 0 (highest) .. 7
  std::uint8_t source_address = 0;  ///< sending ECU's address
  std::string_view transmitter;  ///< DBC node name of the sending ECU
  double period_s = 0.1;         ///< default transmission period [s]
  std::uint8_t signal_count = 0; ///< used entries of signals
  std::array<SignalSpec, kMaxSignalsPerMessage> signals{};  ///< the signals, signal_count of them
};

/// Index of each catalog message in j1939_messages().
enum class MessageIndex : std::uint8_t { kEec1, kEec2, kEec3, kCcvs1, kEtc2, kCount };

/// Number of catalog messages.
inline constexpr std::size_t kMessageCount = static_cast<std::size_t>(MessageIndex::kCount);

/// The catalog, in MessageIndex order.
const std::array<MessageSpec, kMessageCount>& j1939_messages();

/// The catalog entry of one message.
const MessageSpec& j1939_message(MessageIndex index);

/// 29-bit CAN identifier prio<<26 | PGN<<8 | SA of a catalog message (all catalog PGNs are PDU2).
std::uint32_t j1939_can_id(const MessageSpec& message);

/// The PGN a 29-bit identifier carries: for PDU1 (PF < 240) the PS byte is a destination address
/// and is masked off; for PDU2 it is part of the PGN.
std::uint32_t pgn_of_can_id(std::uint32_t can_id);

/// Position of the catalog message with this PGN, or kMessageCount when the catalog has none.
std::size_t find_message(std::uint32_t pgn);

}  // namespace wb
