#pragma once
/// @file
/// Where the frames a decoder reads come from: the closed-loop bus or a recorded log. A run that
/// stops at the frame stream and an estimator that starts from one meet here.

#include "can/can_frame.hpp"

namespace wb {

/// A stream of CAN frames in time order.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame; false when there are no more.
  virtual bool next(CanFrame& frame) = 0;
};

}  // namespace wb
