#include "can/candump_log.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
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

constexpr std::size_t kSecondsDigits = 10;
constexpr std::size_t kMicrosecondDigits = 6;
constexpr std::size_t kStampBytes = 1 + kSecondsDigits + 1 + kMicrosecondDigits + 2;  // "(SSSSSSSSSS.uuuuuu) "
// The longest log line but its interface name: stamp, name, " ", 8 id digits, "#", 16 data digits, "\n".
constexpr std::size_t kLogLineBytes = kStampBytes + 1 + kExtendedIdDigits + 1 + 2 * kMaxDlc + 1;

void append_hex(std::string& line, std::uint32_t value, std::size_t digits) {
  for (std::size_t i = digits; i-- > 0;) line += kHexDigits[value >> (4 * i) & 0xF];
}

// `value` as 8 upper-case hex digits at p, all at once: each nibble spread to a byte of a word,
// most significant first in memory, turned to ASCII ('0' + n, and 7 more from 10 on) and stored.
void put_hex8(char* p, std::uint32_t value) {
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the digits are stored as a little-endian word");
  std::uint64_t x = value;
  x = (x | x << 16) & 0x0000FFFF0000FFFFu;
  x = (x | x << 8) & 0x00FF00FF00FF00FFu;
  x = (x | x << 4) & 0x0F0F0F0F0F0F0F0Fu;
  x = __builtin_bswap64(x);  // the most significant nibble to the first byte
  const std::uint64_t letters = (x + 0x0606060606060606u) >> 4 & 0x0101010101010101u;
  x += 0x3030303030303030u + letters * 7;
  std::memcpy(p, &x, sizeof x);
}

// "00".."99": the two decimal digits of n < 100.
const char* digit_pair(std::uint64_t n) {
  static const std::array<char, 200> pairs = [] {
    std::array<char, 200> t{};
    for (std::size_t i = 0; i < 100; ++i) {
      t[2 * i] = static_cast<char>('0' + i / 10);
      t[2 * i + 1] = static_cast<char>('0' + i % 10);
    }
    return t;
  }();
  return &pairs[2 * n];
}

// `value` as `digits` decimal digits with leading zeros, two at a time; returns the end.
char* put_digits(char* p, std::uint64_t value, std::size_t digits) {
  char* end = p + digits;
  char* q = end;
  for (; q - p >= 2; value /= 100) {
    q -= 2;
    std::copy_n(digit_pair(value % 100), 2, q);
  }
  if (q > p) *--q = static_cast<char>('0' + value % 10);
  return end;
}

// The six digits of a stamp's microseconds: three pairs from three independent divisions, not a
// chain of six (the line's costliest part, written for every frame).
char* put_microseconds(char* p, std::uint64_t micro) {
  p = std::copy_n(digit_pair(micro / 10000), 2, p);
  p = std::copy_n(digit_pair(micro / 100 % 100), 2, p);
  return std::copy_n(digit_pair(micro % 100), 2, p);
}

// "(SSSSSSSSSS.uuuuuu) " for `us` microseconds; returns the end.
char* put_stamp(char* p, std::uint64_t us) {
  *p++ = '(';
  p = put_digits(p, us / kMicrosecondsPerSInt, kSecondsDigits);
  *p++ = '.';
  p = put_microseconds(p, us % kMicrosecondsPerSInt);
  *p++ = ')';
  *p++ = ' ';
  return p;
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
    : out_(out), interface_name_(std::move(interface_name)), format_(format), line_(kLogLineBytes + interface_name_.size(), ' ') {
  // What every line shares: the stamp's punctuation (and second 0's digits), the interface.
  char* p = std::copy(interface_name_.begin(), interface_name_.end(), put_stamp(line_.data(), 0));
  *p = ' ';
}

void CandumpWriter::write(const CanFrame& frame) {
  // "(SSSSSSSSSS.uuuuuu) ": whole microseconds in integers (printf's %f was most of a log's cost)
  WB_CHECK(frame.t_s >= 0.0 && frame.t_s < kMaxLoggedSeconds, "timestamp does not fit");
  WB_CHECK(frame.dlc <= kMaxDlc, "classic CAN frames carry at most 8 bytes");
  const auto us = static_cast<std::uint64_t>(std::llround(frame.t_s * kMicrosecondsPerS));
  const std::size_t id_digits = frame.extended ? kExtendedIdDigits : kStandardIdDigits;
  if (format_ == Format::kLog) {  // the common case, by hand into the reused line: a log of millions of lines
    char* const line = line_.data();
    // A log's frames share their second with the line before: its digits stay in the line.
    const std::uint64_t second = us / kMicrosecondsPerSInt;
    if (second != line_second_) {
      put_digits(line + 1, second, kSecondsDigits);
      line_second_ = second;
    }
    put_microseconds(line + 2 + kSecondsDigits, us % kMicrosecondsPerSInt);
    char* p = line + kStampBytes + interface_name_.size() + 1;
    if (frame.extended) {
      put_hex8(p, frame.id);
    } else {
      char id[kExtendedIdDigits];
      put_hex8(id, frame.id);
      std::copy_n(id + kExtendedIdDigits - kStandardIdDigits, kStandardIdDigits, p);
    }
    p += id_digits;
    *p++ = '#';
    // All eight bytes' digits (the line has room for them), of which the frame's dlc count.
    const auto& d = frame.data;
    put_hex8(p, std::uint32_t{d[0]} << 24 | std::uint32_t{d[1]} << 16 | std::uint32_t{d[2]} << 8 | d[3]);
    put_hex8(p + 8, std::uint32_t{d[4]} << 24 | std::uint32_t{d[5]} << 16 | std::uint32_t{d[6]} << 8 | d[7]);
    p += 2 * frame.dlc;
    *p++ = '\n';
    out_.write(line, static_cast<std::streamsize>(p - line));
    return;
  }
  std::string& line = line_screen_;
  char stamp[kStampBytes];
  line.assign(stamp, put_stamp(stamp, us));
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
