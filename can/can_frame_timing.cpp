#include "can/can_frame_timing.hpp"

#include <array>

#include "core/error.hpp"

namespace wb {

namespace {

constexpr int kTailBits = 10;       // CRC delimiter, ACK slot and delimiter, EOF
constexpr int kCrcBits = 15;
constexpr std::uint16_t kCrcPolynomial = 0x4599;
constexpr int kExtendedStuffedHeader = 54;  // SOF..DLC plus CRC of an extended frame, data excluded
constexpr int kStandardStuffedHeader = 34;
constexpr int kMaxStuffedBits = 1 + 29 + 3 + 3 + 4 + 64 + kCrcBits;  // an upper bound on the stuffed region

// The stuffed region of the frame, SOF to the last CRC bit, one bit per element.
int stuffed_region(const CanFrame& frame, std::array<std::uint8_t, kMaxStuffedBits>& bits) {
  int n = 0;
  const auto put = [&](std::uint32_t value, int count) {
    for (int i = count - 1; i >= 0; --i) bits[n++] = static_cast<std::uint8_t>(value >> i & 1u);
  };
  put(0, 1);  // SOF, dominant
  if (frame.extended) {
    put(frame.id >> 18, 11);
    put(1, 1);  // SRR, recessive
    put(1, 1);  // IDE, recessive
    put(frame.id & 0x3FFFF, 18);
    put(0, 1);  // RTR: a data frame
    put(0, 2);  // r1, r0
  } else {
    put(frame.id, 11);
    put(0, 1);  // RTR
    put(0, 1);  // IDE
    put(0, 1);  // r0
  }
  put(frame.dlc, 4);
  for (int i = 0; i < frame.dlc; ++i) put(frame.data[i], 8);
  put(can_crc15(bits.data(), n), kCrcBits);
  return n;
}

}  // namespace

std::uint16_t can_crc15(const std::uint8_t* bits, int bit_count) {
  std::uint16_t crc = 0;
  for (int i = 0; i < bit_count; ++i) {
    const bool next = ((bits[i] ^ (crc >> 14)) & 1u) != 0;
    crc = static_cast<std::uint16_t>((crc << 1) & 0x7FFF);
    if (next) crc ^= kCrcPolynomial;
  }
  return crc;
}

int frame_bits(const CanFrame& frame, StuffingModel stuffing) {
  WB_CHECK(frame.dlc <= 8, "classic CAN frames carry 0 to 8 bytes");
  const int data_bits = 8 * frame.dlc;
  const int unstuffed = (frame.extended ? 64 : 44) + data_bits;
  switch (stuffing) {
    case StuffingModel::kNone: return unstuffed;
    case StuffingModel::kWorstCase:
      return unstuffed + ((frame.extended ? kExtendedStuffedHeader : kStandardStuffedHeader) + data_bits - 1) / 4;
    case StuffingModel::kExact: {
      std::array<std::uint8_t, kMaxStuffedBits> bits{};
      const int n = stuffed_region(frame, bits);
      WB_CHECK(n + kTailBits == unstuffed, "frame layout and bit count disagree");
      int stuff = 0;
      int run = 1;
      std::uint8_t last = bits[0];
      for (int i = 1; i < n; ++i) {
        if (bits[i] == last) {
          if (++run == 5 && i + 1 <= n) {
            // a stuff bit of the other value follows; it starts a run of its own
            ++stuff;
            last = static_cast<std::uint8_t>(1u - last);
            run = 1;
          }
        } else {
          last = bits[i];
          run = 1;
        }
      }
      return unstuffed + stuff;
    }
  }
  WB_CHECK(false, "stuffing model out of range");
}

}  // namespace wb
