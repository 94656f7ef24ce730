#pragma once
/// @file
/// Encoding of one signal's field, J1939-71 or plain, and Intel (little-endian) bit packing in an
/// 8-byte payload. Physical values are in the catalog's unit; the callers convert to and from SI.
/// A plain field (SignalCoding::kPlain) takes every raw value, two's complement when signed: the
/// physical value is saturated to [min, max] and rounded; there is no not-available code.
///
/// Raw codes (J1939-71 §5.1.4), for a field of n bits:
/// - n a multiple of 8: valid 0 .. 0xFA then all 0xFF bytes (1 byte 0..0xFA, 2 bytes 0..0xFAFF);
///   top byte 0xFE is "error", 0xFF "not available", 0xFB..0xFD reserved.
/// - n = 2 or 4 (states): all ones is "not available", all ones − 1 "error", below that valid
///   (a 2-bit state: 00 off, 01 on, 10 error, 11 not available).
/// Anything not valid decodes as NaN; NaN encodes as "not available".

#include <array>
#include <cstdint>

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

/// Reads bits [start_bit, start_bit + bit_length) of data, Intel order.
std::uint64_t unpack_bits(const std::array<std::uint8_t, 8>& data, int start_bit, int bit_length);

/// pack_bits into a payload of `size` bytes (a multi-packet message sent by the transport
/// protocol), Intel order; the field must lie inside it.
void pack_bits(std::uint8_t* data, std::size_t size, int start_bit, int bit_length, std::uint64_t raw);

/// unpack_bits from a payload of `size` bytes; the field must lie inside it.
std::uint64_t unpack_bits(const std::uint8_t* data, std::size_t size, int start_bit, int bit_length);

}  // namespace wb
