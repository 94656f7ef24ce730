#pragma once
/// @file
/// A recorded log opened by its name: `.asc` is a Vector ASC log, anything else a candump log.

#include <fstream>
#include <memory>
#include <string>

#include "can/log_reader.hpp"

namespace wb {

/// A log file and the reader of its format.
class LogFile final : public FrameSource {
 public:
  /// Opens `path`; throws InputError when it cannot be read.
  explicit LogFile(const std::string& path);

  bool next(CanFrame& frame) override { return reader_->next(frame); }
  /// The reader, for its counts and bad lines.
  const LogReader& reader() const { return *reader_; }

 private:
  std::ifstream in_;
  std::unique_ptr<LogReader> reader_;
};

}  // namespace wb
