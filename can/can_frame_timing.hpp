#pragma once
/// @file
/// How long a classic CAN 2.0 data frame occupies the wire (ISO 11898-1): its bit count, with the
/// stuff bits by one of three models, and the 3-bit intermission that must follow it.
///
/// Unstuffed bits: an extended (29-bit) data frame with n data bytes has 64 + 8n (SOF 1, base id 11,
/// SRR 1, IDE 1, id extension 18, RTR 1, r1 r0 2, DLC 4, data 8n, CRC 15, CRC delimiter 1, ACK 2,
/// EOF 7): 128 for n = 8; a standard (11-bit) one 44 + 8n. Stuffing covers SOF to the end of the
/// CRC (54 + 8n bits extended, 34 + 8n standard): after five equal bits the sender inserts one of
/// the other value, itself counted in the next run.
/// - kExact: the frame's own stuff bits, from its identifier, DLC, data and its CRC-15
///   (polynomial 0x4599): what the wire really carries.
/// - kWorstCase: ⌊(g + 8n − 1)/4⌋, g = 54 extended, 34 standard (Davis, Burns, Bril & Lukkien
///   2007, eq. 3): 29 for an 8-byte extended frame (157 bits), 24 for standard (132).
/// - kNone: no stuff bits.

#include <cstdint>

#include "can/can_frame.hpp"

namespace wb {

/// How the stuff bits of a frame are counted.
enum class StuffingModel { kExact, kWorstCase, kNone };

/// Bits of the intermission (interframe space) after every frame.
inline constexpr int kInterframeBits = 3;

/// Bits the frame occupies on the wire, SOF to the end of EOF (the intermission not included).
int frame_bits(const CanFrame& frame, StuffingModel stuffing);

/// CRC-15 of ISO 11898-1 over `bit_count` bits (MSB first in `bits`, one bit per element).
std::uint16_t can_crc15(const std::uint8_t* bits, int bit_count);

}  // namespace wb
