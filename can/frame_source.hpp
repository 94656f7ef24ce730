#pragma once
/// @file
/// Where the frames of a recorded log come from, for `decode` and `replay`: a candump or ASC
/// reader (can/log_reader.hpp) or frames in memory. Replay hands them to the estimators where the
/// closed-loop bus hands its own, tick by tick (EstimatorBank::on_frame): a run that stops at the
/// frame stream (bus.log) and estimators that start from one meet there.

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
