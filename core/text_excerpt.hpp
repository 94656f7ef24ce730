#pragma once
/// @file
/// A piece of a user's file as a message may show it: quoted, bytes that are not printable ASCII
/// escaped (`\x00`, `\xEF`), long lines cut, so binary garbage never reaches the terminal raw.

#include <cstddef>
#include <string>
#include <string_view>

namespace wb {

/// `text` in single quotes, non-printable bytes as \xNN, cut after `max_chars` characters with "...".
std::string quoted_excerpt(std::string_view text, std::size_t max_chars = 80);

}  // namespace wb
