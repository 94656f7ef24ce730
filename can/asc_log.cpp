#include "can/asc_log.hpp"

#include <fmt/format.h>

#include <array>
#include <cctype>
#include <charconv>
#include <ctime>
#include <string_view>

#include "can/log_text.hpp"
#include "core/error.hpp"

namespace wb {

namespace {

constexpr std::size_t kMaxDlc = 8;
constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;
constexpr std::uint32_t kMaxStandardId = 0x7FF;
constexpr std::string_view kExpectedFrame = "expected 'seconds channel ID[x] Rx|Tx d DLC bytes'";
constexpr std::string_view kExpectedLine =
    "expected a header line (date, base, internal events logged, Begin/End Triggerblock, // comment) or an event "
    "'seconds ...'";
constexpr char kHexDigits[] = "0123456789ABCDEF";

// "Thu Jan 1 12:00:00.000 am 1970", as Vector and python-can date a log.
std::string asc_date(std::int64_t unix_s) {
  static constexpr std::array<const char*, 7> kDays = {"Sun", "Mon", "Tue", "Wed", "Thu", "Fri", "Sat"};
  static constexpr std::array<const char*, 12> kMonths = {"Jan", "Feb", "Mar", "Apr", "May", "Jun",
                                                          "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"};
  const std::time_t t = static_cast<std::time_t>(unix_s);
  std::tm utc{};
  gmtime_r(&t, &utc);
  const int hour12 = utc.tm_hour % 12 == 0 ? 12 : utc.tm_hour % 12;
  return fmt::format("{} {} {} {:02}:{:02}:{:02}.000 {} {}", kDays[static_cast<std::size_t>(utc.tm_wday)],
                     kMonths[static_cast<std::size_t>(utc.tm_mon)], utc.tm_mday, hour12, utc.tm_min, utc.tm_sec,
                     utc.tm_hour < 12 ? "am" : "pm", utc.tm_year + 1900);
}

bool starts_with_word(std::string_view text, std::string_view word) {
  if (text.size() < word.size()) return false;
  for (std::size_t i = 0; i < word.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[i])) != word[i]) return false;
  }
  return text.size() == word.size() || text[word.size()] == ' ' || text[word.size()] == '\t';
}

bool number(std::string_view text, int base, std::uint32_t& value) {
  if (base == 16) return log_text::hex_number(text, value);
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, base);
  return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}

}  // namespace

AscWriter::AscWriter(std::ostream& out, std::int64_t start_unix_s) : out_(out) {
  const std::string date = asc_date(start_unix_s);
  out_ << "date " << date << "\nbase hex  timestamps absolute\ninternal events logged\nBegin Triggerblock " << date
       << "\n   0.000000 Start of measurement\n";
}

void AscWriter::write(const CanFrame& frame) {
  WB_CHECK(frame.dlc <= kMaxDlc, "classic CAN frames carry at most 8 bytes");
  std::string id = fmt::format("{:X}{}", frame.id, frame.extended ? "x" : "");
  line_ = fmt::format("{:10.6f} 1  {:<15} Rx   d {}", frame.t_s, id, static_cast<int>(frame.dlc));
  for (std::size_t i = 0; i < frame.dlc; ++i) {
    line_ += ' ';
    line_ += kHexDigits[frame.data[i] >> 4];
    line_ += kHexDigits[frame.data[i] & 0xF];
  }
  line_ += '\n';
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
}

void AscWriter::finish() {
  if (finished_) return;
  finished_ = true;
  out_ << "End TriggerBlock\n";
}

AscWriter::~AscWriter() {
  try {
    finish();
  } catch (...) {  // a destructor must not throw; a failed stream shows in its state
  }
}

LogReader::Line AscReader::parse_header(std::string_view line, std::string& reason) {
  std::string_view rest = line;
  const std::string_view first = log_text::token(rest);
  const std::size_t at = line.find_first_not_of(" \t");
  const std::string_view text = line.substr(at);
  if (starts_with_word(text, "base")) {
    const std::string_view base = log_text::token(rest);
    const std::string_view timestamps = log_text::token(rest);
    const std::string_view kind = log_text::token(rest);
    base_ = base == "dec" ? 10 : 16;
    relative_ = timestamps == "timestamps" && kind == "relative";
    if ((base != "hex" && base != "dec") || (!timestamps.empty() && timestamps != "timestamps") ||
        (kind != "" && kind != "absolute" && kind != "relative")) {
      reason = "expected 'base hex|dec  timestamps absolute|relative'";
      return Line::kBad;
    }
    return Line::kIgnored;
  }
  const bool header = first.substr(0, 2) == "//" || starts_with_word(text, "date") || starts_with_word(text, "internal") ||
                      starts_with_word(text, "no") || starts_with_word(text, "begin") || starts_with_word(text, "end");
  if (!header) reason = kExpectedLine;
  return header ? Line::kIgnored : Line::kBad;
}

LogReader::Line AscReader::parse(std::string_view line, CanFrame& frame, std::string& reason) {
  if (log_text::blank(line)) return Line::kIgnored;
  std::string_view rest = line;
  const std::string_view stamp = log_text::token(rest);
  double t_s = 0.0;
  if (stamp.empty() || stamp[0] < '0' || stamp[0] > '9' || !log_text::seconds(stamp, t_s)) return parse_header(line, reason);
  if (relative_) t_s += clock_s_;
  clock_s_ = t_s;
  // "channel ID[x] Rx|Tx d DLC bytes"; any other event after a timestamp is passed over
  const std::string_view channel = log_text::token(rest);
  const std::string_view id = log_text::token(rest);
  const std::string_view direction = log_text::token(rest);
  const bool channel_ok = !channel.empty() && channel.find_first_not_of("0123456789") == std::string_view::npos;
  if (!channel_ok || (direction != "Rx" && direction != "Tx")) return Line::kIgnored;
  const std::string_view type = log_text::token(rest);
  if (type == "r" || type == "R") return Line::kIgnored;  // a remote frame: a request, no data
  frame.t_s = t_s;
  frame.extended = !id.empty() && (id.back() == 'x' || id.back() == 'X');
  std::uint32_t dlc = 0;
  bool ok = (type == "d" || type == "D") && number(frame.extended ? id.substr(0, id.size() - 1) : id, base_, frame.id) &&
            frame.id <= (frame.extended ? kMaxExtendedId : kMaxStandardId) && number(log_text::token(rest), base_, dlc) &&
            dlc <= kMaxDlc;
  frame.dlc = static_cast<std::uint8_t>(dlc);
  for (std::size_t i = 0; ok && i < frame.dlc; ++i) {
    std::uint32_t byte = 0;
    ok = number(log_text::token(rest), base_, byte) && byte <= 0xFF;
    frame.data[i] = static_cast<std::uint8_t>(byte);
  }
  if (!ok) reason = kExpectedFrame;
  return ok ? Line::kFrame : Line::kBad;
}

}  // namespace wb
