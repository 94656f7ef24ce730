#include "core/text_excerpt.hpp"

namespace wb {

std::string quoted_excerpt(std::string_view text, std::size_t max_chars) {
  constexpr char kHex[] = "0123456789ABCDEF";
  std::string out = "'";
  std::size_t shown = 0;
  for (const char ch : text) {
    if (shown == max_chars) {
      out += "'...";
      return out;
    }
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
  return out + "'";
}

}  // namespace wb
