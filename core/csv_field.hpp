#pragma once
/// @file
/// One field of a CSV file as RFC 4180 writes it.

#include <string>

namespace wb {

/// `text`, quoted (its quotes doubled) when it holds a comma, a quote or a line end.
std::string csv_field(const std::string& text);

}  // namespace wb
