#include "can/log_file.hpp"

#include <filesystem>

#include "can/asc_log.hpp"
#include "can/candump_log.hpp"
#include "core/error.hpp"

namespace wb {

namespace {

bool ends_with(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

}  // namespace

LogFile::LogFile(const std::string& path) : in_(path, std::ios::binary) {
  if (!in_ || std::filesystem::is_directory(path)) throw InputError(SourceLocation{path, 0, 0, ""}, "cannot open the log for reading");
  if (ends_with(path, ".asc") || ends_with(path, ".ASC")) {
    reader_ = std::make_unique<AscReader>(in_, path);
  } else {
    reader_ = std::make_unique<CandumpReader>(in_, path);
  }
}

}  // namespace wb
