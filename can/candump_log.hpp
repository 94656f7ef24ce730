#pragma once
/// @file
/// candump text logs (linux-can can-utils), the primary log format ([candump], docs/references.md).
/// Written: the `candump -L` format, one frame a line,
///   `(0000000001.020000) can0 0CF00400#FF7D7DE02FFFFFFF`
/// (seconds with 6 decimals, 8 hex digits for an extended id, 3 for a standard one, data in
/// upper-case hex), which python-can's CanutilsLogReader and canplayer read.
/// Read: that format (an optional trailing R/T flag allowed; a remote frame `123#R` carries no
/// data and is passed over) and candump's default screen format with absolute timestamps
/// (`candump -ta`): `(1717747200.123456)  can0  18FEF100   [8]  B0 .. B7`. As python-can does,
/// an id of more than 3 hex digits is extended. Bad lines follow LogReader's rule.

#include <istream>
#include <ostream>
#include <string>

#include "can/can_frame.hpp"
#include "can/log_reader.hpp"

namespace wb {

/// Writes frames as `candump -L` lines, or in candump's default screen format with absolute
/// times (`candump -ta`: `(1717747200.123456)  can0  18FEF100   [8]  FF 00 14 CF FF FF FF FF`).
class CandumpWriter {
 public:
  /// The two formats.
  enum class Format { kLog, kScreen };
  /// Writes to out (which must outlive the writer), naming the interface `interface_name`.
  explicit CandumpWriter(std::ostream& out, std::string interface_name = "can0", Format format = Format::kLog);

  /// Writes one line for frame.
  void write(const CanFrame& frame);

 private:
  std::ostream& out_;
  std::string interface_name_;
  Format format_;
  std::string line_;         // the log format's line, sized for the longest: no allocation per frame
  std::string line_screen_;  // the screen format's
  std::uint64_t line_second_ = 0;  // the whole second line_'s stamp holds
};

/// Reads a candump log (either format above) a frame at a time.
class CandumpReader final : public LogReader {
 public:
  /// Reads `in` (which must outlive the reader), naming `path` in messages.
  CandumpReader(std::istream& in, std::string path) : LogReader(in, std::move(path)) {}

 private:
  Line parse(std::string_view line, CanFrame& frame, std::string& reason) override;
};

}  // namespace wb
