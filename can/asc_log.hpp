#pragma once
/// @file
/// Vector ASC logs, the text format CANoe, CANalyzer and python-can write ([Vector ASC],
/// docs/references.md).
/// Written, as python-can's ASCWriter does:
///   date Thu Jan 1 12:00:00.000 am 1970
///   base hex  timestamps absolute
///   internal events logged
///   Begin Triggerblock Thu Jan 1 12:00:00.000 am 1970
///      0.000000 Start of measurement
///      1.020000 1  CF00400x        Rx   d 8 FF 7D 7D E0 2F FF FF FF
///   End TriggerBlock
/// (seconds since the start with 6 decimals, channel 1, an extended id with a trailing 'x').
/// Read: frame lines `seconds channel ID[x] Rx|Tx d DLC bytes [anything after]`, in hex or decimal
/// as the `base` line says, with timestamps absolute (since the start) or relative (since the line
/// before) as it says. Header lines, comments, remote and error frames and the other events a
/// logger writes (statistics, J1939TP, CAN FD) are passed over; any other line is bad, by
/// LogReader's rule. The date is not read: times are seconds since the measurement's start.

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>

#include "can/can_frame.hpp"
#include "can/log_reader.hpp"

namespace wb {

/// Writes frames as an ASC log: the header at construction, End TriggerBlock at finish().
class AscWriter {
 public:
  /// Writes the header to out (which must outlive the writer), dated `start_unix_s` (UTC).
  explicit AscWriter(std::ostream& out, std::int64_t start_unix_s = 0);

  /// Writes one line for frame.
  void write(const CanFrame& frame);
  /// Writes the last line. Called by the destructor if not before.
  void finish();
  ~AscWriter();
  AscWriter(const AscWriter&) = delete;
  AscWriter& operator=(const AscWriter&) = delete;

 private:
  std::ostream& out_;
  std::string line_;  // reused line buffer: no allocation per frame
  bool finished_ = false;
};

/// Reads an ASC log a frame at a time.
class AscReader final : public LogReader {
 public:
  /// Reads `in` (which must outlive the reader), naming `path` in messages.
  AscReader(std::istream& in, std::string path) : LogReader(in, std::move(path)) {}

 private:
  Line parse(std::string_view line, CanFrame& frame, std::string& reason) override;
  Line parse_header(std::string_view line, std::string& reason);

  int base_ = 16;          // of ids and data bytes
  bool relative_ = false;  // each timestamp since the event before
  double clock_s_ = 0.0;   // the last event's time, for relative timestamps
};

}  // namespace wb
