#pragma once
/// @file
/// What every text log reader shares: lines read in large blocks (memory stays flat whatever the
/// file's size), and the rule for bad lines. A line that does not parse, or whose timestamp is NaN,
/// negative or earlier than the frame before it, is skipped and reported with file, line and
/// reason; the frames around it are kept. A line longer than kMaxLineBytes is one bad line.

#include <cstddef>
#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "can/frame_source.hpp"
#include "core/error.hpp"

namespace wb {

/// The lines of a stream, read a block at a time; a line excludes its "\n" or "\r\n".
class LineStream {
 public:
  /// Lines longer than this are cut here and flagged.
  static constexpr std::size_t kMaxLineBytes = 64 * 1024;

  /// Reads `in`, which must outlive the stream.
  explicit LineStream(std::istream& in);

  /// The next line, valid until the next call; false at the end of the stream.
  bool next(std::string_view& line);
  /// 1-based number of the line last returned.
  long line_number() const { return line_number_; }
  /// The line last returned was longer than kMaxLineBytes and is only its beginning.
  bool cut() const { return cut_; }

 private:
  bool fill();  // moves the unread part to the front and reads more; false when nothing came

  std::istream& in_;
  std::unique_ptr<char[]> buffer_;  // kBlockBytes, left uninitialised: only what was read is looked at
  std::size_t begin_ = 0;  // first unread byte
  std::size_t end_ = 0;    // one past the last byte read
  long line_number_ = 0;
  bool cut_ = false;
  bool skipping_ = false;  // discarding the rest of a cut line
  bool eof_ = false;
};

/// A text log read as frames: the line stream, the bad-line rule and the counts of both.
class LogReader : public FrameSource {
 public:
  /// At most this many bad lines are kept for the report; all of them are counted.
  static constexpr std::size_t kMaxKeptBadLines = 100;

  bool next(CanFrame& frame) final;

  /// The path the messages name.
  const std::string& path() const { return path_; }
  /// Frames returned so far.
  std::uint64_t frames() const { return frames_; }
  /// 1-based number of the line last read.
  long line() const { return lines_.line_number(); }
  /// Bad lines skipped so far.
  std::uint64_t skipped_lines() const { return skipped_; }
  /// The first kMaxKeptBadLines bad lines, each "path:line: reason".
  const std::vector<InputError>& bad_lines() const { return bad_lines_; }
  /// "N bad lines skipped of M" when some were, else "".
  std::string skipped_summary() const;

 protected:
  /// What one line of the format is.
  enum class Line {
    kFrame,    ///< a frame, parsed into the out argument
    kIgnored,  ///< a header, a comment, an event the format may hold: not a frame, not an error
    kBad,      ///< not a line of the format; the reason is in the out argument
  };
  /// Reads `in` (which must outlive the reader), naming `path` in messages.
  LogReader(std::istream& in, std::string path);
  /// Parses one line (without its line end) of the format.
  virtual Line parse(std::string_view line, CanFrame& frame, std::string& reason) = 0;

 private:
  void skip(const std::string& reason);

  LineStream lines_;
  std::string path_;
  std::string reason_;
  double last_t_s_ = 0.0;
  std::uint64_t frames_ = 0;
  std::uint64_t skipped_ = 0;
  std::vector<InputError> bad_lines_;
};

/// Every frame of a log: the frames go to the back of `frames`, bad lines are the reader's.
void read_all(FrameSource& source, std::vector<CanFrame>& frames);

}  // namespace wb
