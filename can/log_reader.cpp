#include "can/log_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "core/text_excerpt.hpp"

namespace wb {

namespace {

constexpr std::size_t kBlockBytes = 1024 * 1024;  // one read: large enough that reading is not a system call per line

}  // namespace

LineStream::LineStream(std::istream& in) : in_(in), buffer_(new char[kBlockBytes]) {}

bool LineStream::fill() {
  if (eof_) return false;
  if (begin_ > 0) {
    std::memmove(buffer_.get(), buffer_.get() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  in_.read(buffer_.get() + end_, static_cast<std::streamsize>(kBlockBytes - end_));
  const auto got = static_cast<std::size_t>(in_.gcount());
  end_ += got;
  if (got == 0) eof_ = true;
  return got > 0;
}

bool LineStream::next(std::string_view& line) {
  for (;;) {
    const char* first = buffer_.get() + begin_;
    const auto* newline = static_cast<const char*>(std::memchr(first, '\n', end_ - begin_));
    const std::size_t available = end_ - begin_;
    std::size_t length = 0;
    bool complete = newline != nullptr;
    if (complete) {
      length = static_cast<std::size_t>(newline - first);
    } else if (available >= kMaxLineBytes || (eof_ && available > 0)) {
      length = std::min(available, kMaxLineBytes);  // a cut line, or the last one without a line end
    } else if (fill()) {
      continue;
    } else if (end_ == begin_) {
      return false;
    } else {
      continue;  // the end of the stream: the rest is the last line
    }
    const bool was_skipping = skipping_;
    begin_ += length + (complete ? 1 : 0);
    skipping_ = !complete && !eof_;
    if (was_skipping) continue;  // the tail of a cut line
    ++line_number_;
    cut_ = length >= kMaxLineBytes;
    if (length > 0 && first[length - 1] == '\r') --length;
    line = std::string_view(first, length);
    return true;
  }
}

LogReader::LogReader(std::istream& in, std::string path) : lines_(in), path_(std::move(path)) {}

void LogReader::skip(const std::string& reason) {
  ++skipped_;
  if (bad_lines_.size() < kMaxKeptBadLines) {
    bad_lines_.emplace_back(SourceLocation{path_, static_cast<int>(lines_.line_number()), 0, ""}, reason);
  }
}

bool LogReader::next(CanFrame& frame) {
  std::string_view line;
  while (lines_.next(line)) {
    if (lines_.cut()) {
      skip("a line longer than " + std::to_string(LineStream::kMaxLineBytes) + " bytes, beginning " + quoted_excerpt(line));
      continue;
    }
    frame = CanFrame{};
    reason_.clear();
    const Line kind = parse(line, frame, reason_);
    if (kind == Line::kIgnored) continue;
    if (kind == Line::kBad) {
      skip(reason_ + ", found " + quoted_excerpt(line));
      continue;
    }
    if (!std::isfinite(frame.t_s) || frame.t_s < 0.0) {
      skip("the timestamp is not a time >= 0, found " + quoted_excerpt(line));
      continue;
    }
    if (frames_ > 0 && frame.t_s < last_t_s_) {
      skip(fmt::format("the timestamp goes back from the frame before ({} s), found {}", last_t_s_, quoted_excerpt(line)));
      continue;
    }
    last_t_s_ = frame.t_s;
    ++frames_;
    return true;
  }
  return false;
}

std::string LogReader::skipped_summary() const {
  if (skipped_ == 0) return "";
  return std::to_string(skipped_) + " bad line" + (skipped_ == 1 ? "" : "s") + " skipped of " +
         std::to_string(lines_.line_number()) + " in " + path_;
}

void read_all(FrameSource& source, std::vector<CanFrame>& frames) {
  CanFrame frame;
  while (source.next(frame)) frames.push_back(frame);
}

}  // namespace wb
