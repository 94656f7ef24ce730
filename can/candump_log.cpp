#include "can/candump_log.hpp"

#include <charconv>
#include <cstdio>
#include <string_view>
#include <utility>

#include "core/error.hpp"
#include "core/text_excerpt.hpp"

namespace wb {

namespace {

constexpr char kHexDigits[] = "0123456789ABCDEF";
constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;
constexpr std::uint32_t kMaxStandardId = 0x7FF;
constexpr std::size_t kStandardIdDigits = 3;
constexpr std::size_t kExtendedIdDigits = 8;
constexpr std::size_t kMaxDlc = 8;
constexpr std::string_view kExpected =
    "expected '(seconds) interface ID#DATA' or '(seconds) interface ID [len] bytes'";

void append_hex(std::string& line, std::uint32_t value, std::size_t digits) {
  for (std::size_t i = digits; i-- > 0;) line += kHexDigits[value >> (4 * i) & 0xF];
}

// A cursor over one line: whitespace-separated tokens, each parsed or rejected.
class LineParser {
 public:
  explicit LineParser(std::string_view line) : rest_(line) {}

  std::string_view token() {
    skip_space();
    std::size_t n = 0;
    while (n < rest_.size() && rest_[n] != ' ' && rest_[n] != '\t') ++n;
    const std::string_view out = rest_.substr(0, n);
    rest_.remove_prefix(n);
    return out;
  }
  bool at_end() {
    skip_space();
    return rest_.empty();
  }

 private:
  void skip_space() {
    while (!rest_.empty() && (rest_.front() == ' ' || rest_.front() == '\t')) rest_.remove_prefix(1);
  }
  std::string_view rest_;
};

bool parse_hex(std::string_view text, std::uint32_t& value) {
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, 16);
  return ec == std::errc() && end == text.data() + text.size();
}

bool parse_byte(std::string_view text, std::uint8_t& byte) {
  std::uint32_t value = 0;
  if (text.size() != 2 || !parse_hex(text, value)) return false;
  byte = static_cast<std::uint8_t>(value);
  return true;
}

// "(seconds)" into t_s.
bool parse_time(std::string_view text, double& t_s) {
  if (text.size() < 3 || text.front() != '(' || text.back() != ')') return false;
  const char* first = text.data() + 1;
  const char* last = text.data() + text.size() - 1;
  const auto [end, ec] = std::from_chars(first, last, t_s);
  return ec == std::errc() && end == last;
}

bool parse_id(std::string_view text, CanFrame& frame) {
  if (!parse_hex(text, frame.id)) return false;
  frame.extended = text.size() > kStandardIdDigits;
  return frame.id <= (frame.extended ? kMaxExtendedId : kMaxStandardId);
}

// "ID#DATA" (candump -L).
bool parse_compact(std::string_view text, CanFrame& frame) {
  const std::size_t hash = text.find('#');
  if (hash == std::string_view::npos || !parse_id(text.substr(0, hash), frame)) return false;
  const std::string_view hex = text.substr(hash + 1);
  if (hex.size() % 2 != 0 || hex.size() > 2 * kMaxDlc) return false;
  frame.dlc = static_cast<std::uint8_t>(hex.size() / 2);
  for (std::size_t i = 0; i < frame.dlc; ++i) {
    if (!parse_byte(hex.substr(2 * i, 2), frame.data[i])) return false;
  }
  return true;
}

// "ID [len] B0 B1 ..." (candump's default screen format); the id token is already consumed.
bool parse_spaced(std::string_view id, LineParser& rest, CanFrame& frame) {
  const std::string_view len = rest.token();
  if (!parse_id(id, frame) || len.size() != 3 || len.front() != '[' || len.back() != ']') return false;
  const char digit = len[1];
  if (digit < '0' || digit > '8') return false;
  frame.dlc = static_cast<std::uint8_t>(digit - '0');
  for (std::size_t i = 0; i < frame.dlc; ++i) {
    if (!parse_byte(rest.token(), frame.data[i])) return false;
  }
  return rest.at_end();
}

bool parse_line(std::string_view line, CanFrame& frame) {
  LineParser parser(line);
  if (!parse_time(parser.token(), frame.t_s)) return false;
  if (parser.token().empty()) return false;  // interface
  const std::string_view id_or_frame = parser.token();
  if (id_or_frame.find('#') == std::string_view::npos) return parse_spaced(id_or_frame, parser, frame);
  if (!parse_compact(id_or_frame, frame)) return false;
  const std::string_view flag = parser.token();
  const bool flag_ok = flag.empty() || flag == "R" || flag == "T" || flag == "r" || flag == "t";
  return flag_ok && parser.at_end();
}

}  // namespace

CandumpWriter::CandumpWriter(std::ostream& out, std::string interface_name)
    : out_(out), interface_name_(std::move(interface_name)) {}

void CandumpWriter::write(const CanFrame& frame) {
  char stamp[40];
  const int n = std::snprintf(stamp, sizeof stamp, "(%017.6f) ", frame.t_s);
  WB_CHECK(n > 0 && static_cast<std::size_t>(n) < sizeof stamp, "timestamp does not fit");
  WB_CHECK(frame.dlc <= kMaxDlc, "classic CAN frames carry at most 8 bytes");
  std::string& line = line_;
  line.assign(stamp, static_cast<std::size_t>(n));
  line += interface_name_;
  line += ' ';
  append_hex(line, frame.id, frame.extended ? kExtendedIdDigits : kStandardIdDigits);
  line += '#';
  for (std::size_t i = 0; i < frame.dlc; ++i) append_hex(line, frame.data[i], 2);
  line += '\n';
  out_.write(line.data(), static_cast<std::streamsize>(line.size()));
}

std::vector<CanFrame> read_candump(std::istream& in, const std::string& path_for_messages) {
  std::vector<CanFrame> frames;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::string_view text(line);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    if (text.find_first_not_of(" \t") == std::string_view::npos) continue;
    CanFrame frame;
    if (!parse_line(text, frame)) {
      throw InputError(SourceLocation{path_for_messages, line_number, 0, ""},
                       std::string(kExpected) + ", found " + quoted_excerpt(text));
    }
    frames.push_back(frame);
  }
  return frames;
}

}  // namespace wb
