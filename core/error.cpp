#include "core/error.hpp"

namespace wb {

std::string format_location(const SourceLocation& where) {
  std::string out;
  if (!where.file.empty()) {
    out += where.file;
    if (where.line > 0) {
      out += ':' + std::to_string(where.line);
      if (where.column > 0) out += ':' + std::to_string(where.column);
    }
    out += ": ";
  }
  if (!where.key.empty()) out += "key '" + where.key + "': ";
  return out;
}

InputError::InputError(const std::string& message) : std::runtime_error(message) {}

InputError::InputError(const SourceLocation& where, const std::string& message)
    : std::runtime_error(format_location(where) + message), where_(where) {}

void fail_check(const char* condition, const char* file, int line, const std::string& what) {
  throw InternalError(std::string("internal error at ") + file + ":" + std::to_string(line) +
                      ": check '" + condition + "' failed: " + what);
}

}  // namespace wb
