#include "can/j1939_codec.hpp"

#include <algorithm>
#include <cmath>

#include <string>

#include "core/error.hpp"

namespace wb {

namespace {

constexpr int kPayloadBits = 64;
constexpr int kByteBits = 8;
constexpr std::uint64_t kValidTopByte = 0xFA;
constexpr std::uint64_t kErrorTopByte = 0xFE;

std::uint64_t all_ones(int bit_length) {
  return bit_length >= kPayloadBits ? ~std::uint64_t{0} : (std::uint64_t{1} << bit_length) - 1;
}

bool is_state(int bit_length) { return bit_length == 2 || bit_length == 4; }

void check_length(int bit_length) {
  WB_CHECK(is_state(bit_length) ||
               (bit_length % kByteBits == 0 && bit_length > 0 && bit_length <= 32),
           "J1939 fields are 2 or 4 bits or whole bytes up to 4");
}

std::uint64_t load(const std::array<std::uint8_t, 8>& data) {
  std::uint64_t word = 0;
  for (int i = 7; i >= 0; --i) word = word << kByteBits | data[i];
  return word;
}

}  // namespace

std::uint64_t raw_valid_max(int bit_length) {
  check_length(bit_length);
  if (is_state(bit_length)) return all_ones(bit_length) - 2;
  const int low_bits = bit_length - kByteBits;
  return kValidTopByte << low_bits | all_ones(low_bits);
}

std::uint64_t raw_not_available(int bit_length) {
  check_length(bit_length);
  return all_ones(bit_length);
}

std::uint64_t raw_error(int bit_length) {
  check_length(bit_length);
  if (is_state(bit_length)) return all_ones(bit_length) - 1;
  const int low_bits = bit_length - kByteBits;
  return kErrorTopByte << low_bits | all_ones(low_bits);
}

std::uint64_t encode_raw(const SignalSpec& signal, double physical) {
  if (signal.coding == SignalCoding::kPlain) {
    WB_CHECK(!std::isnan(physical), "plain signal '" + signal.name + "' has no not-available code");
    const double steps = std::floor((std::clamp(physical, signal.min, signal.max) - signal.offset) / signal.factor + 0.5);
    const auto value = static_cast<std::int64_t>(steps);
    return static_cast<std::uint64_t>(value) & all_ones(signal.bit_length);  // two's complement in the field
  }
  if (std::isnan(physical)) return raw_not_available(signal.bit_length);
  const double clamped = std::clamp(physical, signal.min, signal.max);
  const double steps = std::floor((clamped - signal.offset) / signal.factor + 0.5);
  const double top = static_cast<double>(raw_valid_max(signal.bit_length));
  return static_cast<std::uint64_t>(std::clamp(steps, 0.0, top));
}

double decode_raw(const SignalSpec& signal, std::uint64_t raw) {
  if (signal.coding == SignalCoding::kPlain) {
    const std::uint64_t sign_bit = std::uint64_t{1} << (signal.bit_length - 1);
    const double value = signal.is_signed && (raw & sign_bit) != 0
                             ? -static_cast<double>((~raw & all_ones(signal.bit_length)) + 1)
                             : static_cast<double>(raw);
    return signal.offset + signal.factor * value;
  }
  if (raw > raw_valid_max(signal.bit_length)) return std::nan("");
  return signal.offset + signal.factor * static_cast<double>(raw);
}

void pack_bits(std::array<std::uint8_t, 8>& data, int start_bit, int bit_length, std::uint64_t raw) {
  WB_CHECK(start_bit >= 0 && bit_length > 0 && start_bit + bit_length <= kPayloadBits,
           "field outside the 8-byte payload");
  const std::uint64_t mask = all_ones(bit_length);
  WB_CHECK((raw & ~mask) == 0, "raw value wider than its field");
  std::uint64_t word = load(data);
  word = (word & ~(mask << start_bit)) | raw << start_bit;
  for (std::size_t i = 0; i < data.size(); ++i) {
    data[i] = static_cast<std::uint8_t>(word >> (kByteBits * i));
  }
}

std::uint64_t unpack_bits(const std::array<std::uint8_t, 8>& data, int start_bit, int bit_length) {
  WB_CHECK(start_bit >= 0 && bit_length > 0 && start_bit + bit_length <= kPayloadBits,
           "field outside the 8-byte payload");
  return load(data) >> start_bit & all_ones(bit_length);
}

namespace {

constexpr int kMaxLongFieldBits = 64;

void check_long_field(std::size_t size, int start_bit, int bit_length) {
  WB_CHECK(start_bit >= 0 && bit_length > 0 && bit_length <= kMaxLongFieldBits &&
               static_cast<std::size_t>(start_bit + bit_length) <= kByteBits * size,
           "field outside the payload");
}

}  // namespace

void pack_bits(std::uint8_t* data, std::size_t size, int start_bit, int bit_length, std::uint64_t raw) {
  check_long_field(size, start_bit, bit_length);
  WB_CHECK((raw & ~all_ones(bit_length)) == 0, "raw value wider than its field");
  for (int b = 0; b < bit_length; ++b) {
    const int bit = start_bit + b;
    const auto mask = static_cast<std::uint8_t>(1u << (bit % kByteBits));
    std::uint8_t& byte = data[bit / kByteBits];
    byte = static_cast<std::uint8_t>((raw >> b & 1u) != 0 ? byte | mask : byte & ~mask);
  }
}

std::uint64_t unpack_bits(const std::uint8_t* data, std::size_t size, int start_bit, int bit_length) {
  check_long_field(size, start_bit, bit_length);
  const int first = start_bit / kByteBits;
  const int last = (start_bit + bit_length - 1) / kByteBits;
  if (last - first < kByteBits) {  // the field lies in 8 bytes or fewer: one word
    std::uint64_t word = 0;
    for (int i = last; i >= first; --i) word = word << kByteBits | data[i];
    return word >> (start_bit % kByteBits) & all_ones(bit_length);
  }
  std::uint64_t raw = 0;
  for (int b = bit_length - 1; b >= 0; --b) {
    const int bit = start_bit + b;
    raw = raw << 1 | (data[bit / kByteBits] >> (bit % kByteBits) & 1u);
  }
  return raw;
}

}  // namespace wb
