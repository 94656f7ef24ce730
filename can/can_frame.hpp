#pragma once
/// @file
/// One classic CAN frame as it appears on the bus and in a log.

#include <array>
#include <cstdint>

namespace wb {

/// A classic CAN 2.0 frame with its bus timestamp.
struct CanFrame {
  double t_s = 0.0;                    ///< time the frame was on the bus [s], not rounded to the tick
  std::uint32_t id = 0;                ///< identifier: 29 bits when extended, 11 bits otherwise
  bool extended = true;                ///< 29-bit identifier (all J1939 frames)
  std::uint8_t dlc = 8;                ///< data length code, 0..8
  std::array<std::uint8_t, 8> data{};  ///< payload; bytes past dlc are zero
};

}  // namespace wb
