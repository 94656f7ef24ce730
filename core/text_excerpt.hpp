#pragma once
/// @file
/// A piece of a user's file as a message may show it: bytes that are not printable ASCII escaped
/// (`\x00`, `\xEF`) and long lines cut, so binary garbage never reaches the terminal raw.

#include <cstddef>
#include <string>
#include <string_view>

namespace wb {

/// `text` with non-printable bytes as \xNN, cut after `max_chars` characters with "...".
std::string printable_text(std::string_view text, std::size_t max_chars = 200);
/// printable_text() of `text` in single quotes (the "..." of a cut line after the closing quote).
std::string quoted_excerpt(std::string_view text, std::size_t max_chars = 80);

}  // namespace wb
