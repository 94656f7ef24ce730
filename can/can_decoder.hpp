#pragma once
/// @file
/// Decodes frames into a SignalSnapshot, in SI (J1939 percentages become fractions, rpm rad/s, km/h
/// m/s), by the vehicle's catalog. J1939 messages are found by PGN whatever the source address;
/// error and not-available codes become NaN. Frames the catalog does not know are counted and ignored.

#include <cstdint>

#include "can/can_frame.hpp"
#include "can/message_catalog.hpp"
#include "core/signal_snapshot.hpp"

namespace wb {

/// The estimators' side of the bus: frames in, latest signal values out.
class CanDecoder {
 public:
  /// Decodes by `catalog`, which must outlive the decoder.
  explicit CanDecoder(const MessageCatalog& catalog) : catalog_(catalog) {}
  /// Sets every catalog signal the frame carries in out, stamped with frame.t_s. A signal whose
  /// field lies past the frame's dlc is left as it was.
  void decode(const CanFrame& frame, SignalSnapshot& out);

  /// Frames ignored so far: identifiers the catalog does not have.
  std::uint64_t unknown_frames() const { return unknown_frames_; }

 private:
  const MessageCatalog& catalog_;
  std::uint64_t unknown_frames_ = 0;
};

}  // namespace wb
