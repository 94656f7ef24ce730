#include "can/candump_log.hpp"

#include <cmath>
#include <cstdint>
#include <string_view>
#include <utility>

#include "can/log_text.hpp"
#include "core/error.hpp"

namespace wb {

namespace {

constexpr char kHexDigits[] = "0123456789ABCDEF";
constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;
constexpr std::uint32_t kMaxStandardId = 0x7FF;
constexpr std::size_t kStandardIdDigits = 3;
constexpr std::size_t kExtendedIdDigits = 8;
constexpr std::size_t kMaxDlc = 8;
constexpr double kMicrosecondsPerS = 1e6;
constexpr std::uint64_t kMicrosecondsPerSInt = 1000000;
constexpr double kMaxLoggedSeconds = 1e10;  // ten digits of seconds, as candump writes them
constexpr std::string_view kExpected =
    "expected '(seconds) interface ID#DATA' or '(seconds) interface ID [len] bytes'";

void append_hex(std::string& line, std::uint32_t value, std::size_t digits) {
  for (std::size_t i = digits; i-- > 0;) line += kHexDigits[value >> (4 * i) & 0xF];
}

bool parse_id(std::string_view text, CanFrame& frame) {
  if (!log_text::hex_number(text, frame.id)) return false;
  frame.extended = text.size() > kStandardIdDigits;
  return frame.id <= (frame.extended ? kMaxExtendedId : kMaxStandardId);
}

// "B0B1..." after the '#' of candump -L.
bool parse_compact_data(std::string_view hex, CanFrame& frame) {
  if (hex.size() % 2 != 0 || hex.size() > 2 * kMaxDlc) return false;
  frame.dlc = static_cast<std::uint8_t>(hex.size() / 2);
  for (std::size_t i = 0; i < frame.dlc; ++i) {
    if (!log_text::hex_byte(hex.data() + 2 * i, frame.data[i])) return false;
  }
  return true;
}

// "[len] B0 B1 ..." (candump's default screen format).
bool parse_spaced_data(std::string_view rest, CanFrame& frame) {
  const std::string_view len = log_text::token(rest);
  if (len.size() != 3 || len.front() != '[' || len.back() != ']' || len[1] < '0' || len[1] > '8') return false;
  frame.dlc = static_cast<std::uint8_t>(len[1] - '0');
  for (std::size_t i = 0; i < frame.dlc; ++i) {
    const std::string_view byte = log_text::token(rest);
    if (byte.size() != 2 || !log_text::hex_byte(byte.data(), frame.data[i])) return false;
  }
  return log_text::blank(rest);
}

// The common line, "(seconds) interface ID#DATA" with single spaces, in one pass (a log is read at
// millions of lines a second); false sends the line to the general parser, which also says why.
bool parse_common(std::string_view line, CanFrame& frame) {
  const char* p = line.data();
  const char* const end = p + line.size();
  if (p == end || *p++ != '(') return false;
  std::uint64_t n = 0;
  int significant = 0, decimals = -1;
  for (; p < end && *p != ')'; ++p) {
    if (*p == '.') {
      if (decimals >= 0) return false;
      decimals = 0;
      continue;
    }
    const auto digit = static_cast<unsigned>(*p - '0');
    if (digit > 9 || ((n != 0 || digit != 0) && ++significant > log_text::kMaxExactDigits)) return false;
    n = n * 10 + digit;
    if (decimals >= 0) ++decimals;
  }
  if (p == end || decimals <= 0 || decimals > log_text::kMaxExactDigits) return false;
  frame.t_s = static_cast<double>(n) / log_text::kPow10[static_cast<std::size_t>(decimals)];
  if (++p == end || *p++ != ' ') return false;
  const char* const interface = p;
  while (p < end && *p != ' ') ++p;
  if (p == interface || p == end) return false;
  const char* const id = ++p;
  std::uint32_t value = 0;
  for (; p < end && *p != '#'; ++p) {
    const int digit = log_text::hex_digit(*p);
    if (digit < 0 || p - id == kExtendedIdDigits) return false;
    value = value << 4 | static_cast<std::uint32_t>(digit);
  }
  const auto digits = static_cast<std::size_t>(p - id);
  if (p == end || digits == 0) return false;
  frame.id = value;
  frame.extended = digits > kStandardIdDigits;
  if (value > (frame.extended ? kMaxExtendedId : kMaxStandardId)) return false;
  std::size_t k = 0;
  for (++p; end - p >= 2 && k < kMaxDlc && log_text::hex_byte(p, frame.data[k]); p += 2) ++k;
  frame.dlc = static_cast<std::uint8_t>(k);
  return p == end;  // anything after the data (a flag, an odd digit, a ninth byte): the general parser
}

bool is_flag(std::string_view flag) { return flag.empty() || flag == "R" || flag == "T" || flag == "r" || flag == "t"; }

}  // namespace

CandumpWriter::CandumpWriter(std::ostream& out, std::string interface_name, Format format)
    : out_(out), interface_name_(std::move(interface_name)), format_(format) {}

void CandumpWriter::write(const CanFrame& frame) {
  // "(SSSSSSSSSS.uuuuuu) ": whole microseconds in integers (printf's %f was most of a log's cost)
  WB_CHECK(frame.t_s >= 0.0 && frame.t_s < kMaxLoggedSeconds, "timestamp does not fit");
  WB_CHECK(frame.dlc <= kMaxDlc, "classic CAN frames carry at most 8 bytes");
  const auto us = static_cast<std::uint64_t>(std::llround(frame.t_s * kMicrosecondsPerS));
  char stamp[] = "(0000000000.000000) ";
  std::uint64_t whole = us / kMicrosecondsPerSInt, micro = us % kMicrosecondsPerSInt;
  for (int i = 17; i >= 12; --i, micro /= 10) stamp[i] = static_cast<char>('0' + micro % 10);
  for (int i = 10; i >= 1; --i, whole /= 10) stamp[i] = static_cast<char>('0' + whole % 10);
  std::string& line = line_;
  line.assign(stamp, sizeof stamp - 1);
  const std::size_t id_digits = frame.extended ? kExtendedIdDigits : kStandardIdDigits;
  if (format_ == Format::kLog) {  // the common case, by hand: a log of millions of lines
    line += interface_name_;
    const std::size_t at = line.size();
    line.resize(at + 1 + id_digits + 1 + 2 * frame.dlc + 1);
    char* p = &line[at];
    *p++ = ' ';
    for (std::size_t i = id_digits; i-- > 0;) *p++ = kHexDigits[frame.id >> (4 * i) & 0xF];
    *p++ = '#';
    for (std::size_t i = 0; i < frame.dlc; ++i) {
      *p++ = kHexDigits[frame.data[i] >> 4];
      *p++ = kHexDigits[frame.data[i] & 0xF];
    }
    *p = '\n';
  } else {
    line += ' ';
    line += interface_name_;
    line += "  ";
    if (!frame.extended) line.append(kExtendedIdDigits - kStandardIdDigits, ' ');  // ids right-aligned, as candump prints them
    append_hex(line, frame.id, id_digits);
    line += "   [";
    line += static_cast<char>('0' + frame.dlc);
    line += ']';
    for (std::size_t i = 0; i < frame.dlc; ++i) {
      line += i == 0 ? "  " : " ";
      append_hex(line, frame.data[i], 2);
    }
    line += '\n';
  }
  out_.write(line.data(), static_cast<std::streamsize>(line.size()));
}

LogReader::Line CandumpReader::parse(std::string_view line, CanFrame& frame, std::string& reason) {
  if (parse_common(line, frame)) return Line::kFrame;
  frame = CanFrame{};
  if (log_text::blank(line)) return Line::kIgnored;
  std::string_view rest = line;
  const std::string_view stamp = log_text::token(rest);
  const std::string_view interface = log_text::token(rest);
  const std::string_view id_or_frame = log_text::token(rest);
  bool ok = stamp.size() >= 3 && stamp.front() == '(' && stamp.back() == ')' &&
            log_text::seconds(stamp.substr(1, stamp.size() - 2), frame.t_s) && !interface.empty();
  const std::size_t hash = ok ? id_or_frame.find('#') : std::string_view::npos;
  if (ok && hash == std::string_view::npos) {
    ok = parse_id(id_or_frame, frame) && parse_spaced_data(rest, frame);
  } else if (ok) {
    const std::string_view data = id_or_frame.substr(hash + 1);
    ok = parse_id(id_or_frame.substr(0, hash), frame) && is_flag(log_text::token(rest)) && log_text::blank(rest);
    if (ok && !data.empty() && (data[0] == 'R' || data[0] == 'r')) return Line::kIgnored;  // a remote frame: a request, no data
    ok = ok && parse_compact_data(data, frame);
  }
  if (!ok) reason = kExpected;
  return ok ? Line::kFrame : Line::kBad;
}

}  // namespace wb
