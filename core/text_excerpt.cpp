#include "core/text_excerpt.hpp"

namespace wb {
namespace {

constexpr std::string_view kCut = "...";

// Appends text escaped to out, at most max_chars of it; returns whether it was cut.
bool append_printable(std::string& out, std::string_view text, std::size_t max_chars) {
  constexpr char kHex[] = "0123456789ABCDEF";
  std::size_t shown = 0;
  for (const char ch : text) {
    if (shown == max_chars) return true;
    const auto byte = static_cast<unsigned char>(ch);
    if (byte >= 0x20 && byte < 0x7F) {
      out += ch;
    } else {
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xF];
    }
    ++shown;
  }
  return false;
}

}  // namespace

std::string printable_text(std::string_view text, std::size_t max_chars) {
  std::string out;
  if (append_printable(out, text, max_chars)) out += kCut;
  return out;
}

std::string quoted_excerpt(std::string_view text, std::size_t max_chars) {
  std::string out = "'";
  const bool cut = append_printable(out, text, max_chars);
  out += '\'';
  if (cut) out += kCut;
  return out;
}

}  // namespace wb
