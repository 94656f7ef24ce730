#include "can/can_frame_timing.hpp"

#include <algorithm>
#include <array>

#include "core/error.hpp"

namespace wb {

namespace {

constexpr int kTailBits = 10;       // CRC delimiter, ACK slot and delimiter, EOF
constexpr int kCrcBits = 15;
constexpr std::uint16_t kCrcPolynomial = 0x4599;
constexpr int kExtendedStuffedHeader = 54;  // SOF..DLC plus CRC of an extended frame, data excluded
constexpr int kStandardStuffedHeader = 34;
// CRC-15 of one byte fed MSB first into a register holding `crc`, by table (ISO 11898-1's
// polynomial; can_crc15 is the bitwise definition).
const std::array<std::uint16_t, 256>& crc15_table() {
  static const std::array<std::uint16_t, 256> table = [] {
    std::array<std::uint16_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t crc = i << 7;
      for (int b = 0; b < 8; ++b) crc = (crc & 0x4000u) != 0 ? ((crc << 1) & 0x7FFFu) ^ kCrcPolynomial : (crc << 1) & 0x7FFFu;
      t[i] = static_cast<std::uint16_t>(crc);
    }
    return t;
  }();
  return table;
}

// The stuffing state after a bit on the wire: its value and how many equal bits end there (1..4:
// a fifth is followed at once by a stuff bit of the other value, which starts a run of its own).
struct StuffState {
  std::uint8_t value;
  std::uint8_t run;
};

StuffState stuff_step(StuffState s, unsigned bit, int& stuff) {
  if (bit != s.value) return {static_cast<std::uint8_t>(bit), 1};
  if (++s.run < 5) return s;
  ++stuff;
  return {static_cast<std::uint8_t>(1u - s.value), 1};
}

// For each state and byte (MSB first): the state after it and the stuff bits it needs. Eight bits
// at a time, so that a frame is a dozen lookups.
struct StuffEntry {
  StuffState next;
  std::uint8_t stuff;
};
const std::array<StuffEntry, 8 * 256>& stuff_table() {
  static const std::array<StuffEntry, 8 * 256> table = [] {
    std::array<StuffEntry, 8 * 256> t{};
    for (unsigned state = 0; state < 8; ++state) {
      for (unsigned byte = 0; byte < 256; ++byte) {
        StuffState s{static_cast<std::uint8_t>(state / 4), static_cast<std::uint8_t>(state % 4 + 1)};
        int stuff = 0;
        for (int i = 7; i >= 0; --i) s = stuff_step(s, byte >> i & 1u, stuff);
        t[state * 256 + byte] = {s, static_cast<std::uint8_t>(stuff)};
      }
    }
    return t;
  }();
  return table;
}

// The stuffed region fed to the CRC and the stuffing together, MSB first: a few bits one at a
// time, then whole bytes by table.
class StuffedRegion {
 public:
  void put(std::uint64_t value, int count) {
    for (; count % 8 != 0; --count) bit(static_cast<unsigned>(value >> (count - 1)) & 1u);
    for (; count > 0; count -= 8) byte(static_cast<unsigned>(value >> (count - 8)) & 0xFFu);
  }
  /// Ends the region with its CRC; the stuff bits of it all.
  int finish() {
    const std::uint32_t crc = crc_;  // the CRC is stuffed too, but not fed to itself
    for (int i = kCrcBits - 1; i >= 0; --i) state_ = stuff_step(state_, crc >> i & 1u, stuff_);
    return stuff_;
  }
  int bits() const { return bits_; }

 private:
  void bit(unsigned b) {
    const bool next = ((b ^ (crc_ >> 14)) & 1u) != 0;
    crc_ = (crc_ << 1) & 0x7FFFu;
    if (next) crc_ ^= kCrcPolynomial;
    state_ = first_ ? StuffState{static_cast<std::uint8_t>(b), 1} : stuff_step(state_, b, stuff_);
    first_ = false;
    ++bits_;
  }
  void byte(unsigned b) {
    if (first_) {  // the region's first bit starts the first run
      for (int i = 7; i >= 0; --i) bit(b >> i & 1u);
      return;
    }
    crc_ = ((crc_ << 8) & 0x7FFFu) ^ crc15_table()[((crc_ >> 7) ^ b) & 0xFFu];
    const StuffEntry& e = stuff_table()[(state_.value * 4u + state_.run - 1u) * 256u + b];
    state_ = e.next;
    stuff_ += e.stuff;
    bits_ += 8;
  }

  std::uint32_t crc_ = 0;
  StuffState state_{0, 1};
  bool first_ = true;
  int stuff_ = 0;
  int bits_ = 0;
};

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
      StuffedRegion region;
      region.put(0, 1);  // SOF, dominant
      if (frame.extended) {
        // base id, SRR and IDE recessive, id extension, RTR (a data frame), r1 r0
        region.put(std::uint64_t{frame.id >> 18} << 2 | 3u, 13);
        region.put(std::uint64_t{frame.id & 0x3FFFFu} << 3, 21);
      } else {
        region.put(std::uint64_t{frame.id} << 3, 14);  // id, RTR, IDE, r0
      }
      region.put(frame.dlc, 4);
      for (int i = 0; i < frame.dlc; ++i) region.put(frame.data[i], 8);
      WB_CHECK(region.bits() + kCrcBits + kTailBits == unstuffed, "frame layout and bit count disagree");
      return unstuffed + region.finish();
    }
  }
  WB_CHECK(false, "stuffing model out of range");
}

}  // namespace wb
