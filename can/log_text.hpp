#pragma once
/// @file
/// The pieces of a text log line both readers parse, written for speed (a log of millions of frames
/// is read at several million lines a second): hex digits by table, and decimal seconds as an integer
/// count of their last digit divided once, which is the correctly rounded double of the decimal (as
/// std::from_chars gives, and so as the writer's value read back).

#include <array>
#include <charconv>
#include <cstdint>
#include <string_view>

namespace wb::log_text {

/// The value of a hex digit, or -1.
inline int hex_digit(char c) {
  static constexpr std::array<std::int8_t, 256> kTable = [] {
    std::array<std::int8_t, 256> t{};
    for (auto& x : t) x = -1;
    for (int i = 0; i < 10; ++i) t[static_cast<std::size_t>('0' + i)] = static_cast<std::int8_t>(i);
    for (int i = 0; i < 6; ++i) {
      t[static_cast<std::size_t>('A' + i)] = static_cast<std::int8_t>(10 + i);
      t[static_cast<std::size_t>('a' + i)] = static_cast<std::int8_t>(10 + i);
    }
    return t;
  }();
  return kTable[static_cast<unsigned char>(c)];
}

/// Two hex digits at p into byte; false if either is not one.
inline bool hex_byte(const char* p, std::uint8_t& byte) {
  const int hi = hex_digit(p[0]), lo = hex_digit(p[1]);
  byte = static_cast<std::uint8_t>(static_cast<unsigned>(hi) << 4 | static_cast<unsigned>(lo));  // unsigned: no shift of −1
  return (hi | lo) >= 0;
}

/// A whole token of hex digits (1 to 8) into value.
inline bool hex_number(std::string_view text, std::uint32_t& value) {
  if (text.empty() || text.size() > 8) return false;
  value = 0;
  for (const char c : text) {
    const int d = hex_digit(c);
    if (d < 0) return false;
    value = value << 4 | static_cast<std::uint32_t>(d);
  }
  return true;
}

/// Digits of a decimal a double holds exactly as an integer (below 2^53).
inline constexpr int kMaxExactDigits = 15;
/// Powers of ten up to kMaxExactDigits, each exact.
inline constexpr std::array<double, kMaxExactDigits + 1> kPow10 = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                                                   1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

/// Decimal seconds ("1717747200.123456", "0.02") into t_s. Anything else std::from_chars reads
/// (an exponent, "nan", "inf") is read by it, so that the log reader can refuse it by its value.
inline bool seconds(std::string_view text, double& t_s) {
  constexpr int kMaxDigits = kMaxExactDigits;
  std::uint64_t n = 0;
  int significant = 0, decimals = -1;
  bool digits = false, fast = true;
  for (const char c : text) {
    if (c == '.' && decimals < 0) {
      decimals = 0;
      continue;
    }
    if (c < '0' || c > '9') {
      fast = false;
      break;
    }
    digits = true;
    if ((n != 0 || c != '0') && ++significant > kMaxDigits) fast = false;
    n = n * 10 + static_cast<std::uint64_t>(c - '0');
    if (decimals >= 0 && ++decimals > kMaxDigits) fast = false;
  }
  if (fast && digits && decimals != 0) {
    t_s = static_cast<double>(n) / kPow10[static_cast<std::size_t>(decimals < 0 ? 0 : decimals)];
    return true;
  }
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), t_s);
  return ec == std::errc() && end == text.data() + text.size() && !text.empty();
}

/// The text up to the next space or tab, removed from `rest` with the blanks before it.
inline std::string_view token(std::string_view& rest) {
  std::size_t i = 0;
  while (i < rest.size() && (rest[i] == ' ' || rest[i] == '\t')) ++i;
  std::size_t j = i;
  while (j < rest.size() && rest[j] != ' ' && rest[j] != '\t') ++j;
  const std::string_view out = rest.substr(i, j - i);
  rest.remove_prefix(j);
  return out;
}

/// Nothing but blanks is left.
inline bool blank(std::string_view rest) { return rest.find_first_not_of(" \t") == std::string_view::npos; }

}  // namespace wb::log_text
