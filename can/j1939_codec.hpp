#pragma once
/// @file
/// Encoding of one signal's field, J1939-71 or plain, and bit packing in an 8-byte payload, Intel
/// (little-endian) or Motorola (big-endian, with a DBC's start-bit convention). Physical values are
/// in the catalog's unit; the callers convert to and from SI.
/// A plain field (SignalCoding::kPlain) takes every raw value, two's complement when signed, or an
/// IEEE float (ValueType): the physical value is saturated to [min, max] when min < max (a DBC's
/// [0|0] gives no range) and to what the field holds, and rounded; there is no not-available code.
///
/// Raw codes (J1939-71 §5.1.4), for a field of n bits:
/// - n a multiple of 8: valid 0 .. 0xFA then all 0xFF bytes (1 byte 0..0xFA, 2 bytes 0..0xFAFF);
///   top byte 0xFE is "error", 0xFF "not available", 0xFB..0xFD reserved.
/// - n = 2 or 4 (states): all ones is "not available", all ones − 1 "error", below that valid
///   (a 2-bit state: 00 off, 01 on, 10 error, 11 not available).
/// Anything not valid decodes as NaN; NaN encodes as "not available".

#include <array>
#include <cstdint>

#include "can/can_frame.hpp"
#include "can/message_catalog.hpp"

namespace wb {

/// Largest valid raw value of a field of bit_length bits (0xFA, 0xFAFF, 1 for a 2-bit state).
std::uint64_t raw_valid_max(int bit_length);

/// The "not available" code of a field: all ones.
std::uint64_t raw_not_available(int bit_length);

/// The "error" code of a field: 0xFE, 0xFEFF, 2 for a 2-bit state.
std::uint64_t raw_error(int bit_length);

/// Raw field for a physical value: saturated to [min, max], rounded to the nearest step; NaN gives
/// "not available".
std::uint64_t encode_raw(const SignalSpec& signal, double physical);

/// Physical value of a raw field; NaN for error, not-available and reserved codes.
double decode_raw(const SignalSpec& signal, std::uint64_t raw);

/// Writes raw into bits [start_bit, start_bit + bit_length) of data, Intel order (bit 0 is the LSB
/// of byte 0). Bits of raw above bit_length must be zero.
void pack_bits(std::array<std::uint8_t, 8>& data, int start_bit, int bit_length, std::uint64_t raw);
/// The same on the payload as one little-endian word (byte 0 its low byte): what a frame's
/// encoder packs every field into before it stores the word once (store_payload).
std::uint64_t pack_bits(std::uint64_t word, int start_bit, int bit_length, std::uint64_t raw);
/// Writes a little-endian payload word into the 8 data bytes.
void store_payload(std::array<std::uint8_t, 8>& data, std::uint64_t word);

/// Reads bits [start_bit, start_bit + bit_length) of data, Intel order.
std::uint64_t unpack_bits(const std::array<std::uint8_t, 8>& data, int start_bit, int bit_length);

/// Writes raw into a Motorola field whose most significant bit is DBC bit msb_bit (bit b of byte
/// k is 8k + b); the field runs from there towards bit 0 of that byte and on into the next byte's
/// bit 7. Bits of raw above bit_length must be zero.
void pack_bits_motorola(std::array<std::uint8_t, 8>& data, int msb_bit, int bit_length, std::uint64_t raw);

/// Reads the Motorola field whose most significant bit is DBC bit msb_bit.
std::uint64_t unpack_bits_motorola(const std::array<std::uint8_t, 8>& data, int msb_bit, int bit_length);

/// True when the signal's field, in its byte order, lies inside the first payload_bytes bytes.
bool field_fits(const SignalSpec& signal, int payload_bytes);

/// Writes the raw field of `signal` into data, in the signal's byte order.
void pack_signal(std::array<std::uint8_t, 8>& data, const SignalSpec& signal, std::uint64_t raw);

/// Reads the raw field of `signal` from data, in the signal's byte order.
std::uint64_t unpack_signal(const std::array<std::uint8_t, 8>& data, const SignalSpec& signal);

/// The low bit_length bits of raw as a two's complement number.
std::int64_t sign_extend(std::uint64_t raw, int bit_length);

/// True when `frame` of `message` carries `signal`: its bits lie within the DLC and, when it is
/// multiplexed, the message's multiplexor holds its multiplexer_value.
bool frame_carries(const CanFrame& frame, const MessageSpec& message, const SignalSpec& signal);

/// pack_bits into a payload of `size` bytes (a multi-packet message sent by the transport
/// protocol), Intel order; the field must lie inside it.
void pack_bits(std::uint8_t* data, std::size_t size, int start_bit, int bit_length, std::uint64_t raw);

/// unpack_bits from a payload of `size` bytes; the field must lie inside it.
std::uint64_t unpack_bits(const std::uint8_t* data, std::size_t size, int start_bit, int bit_length);

}  // namespace wb
