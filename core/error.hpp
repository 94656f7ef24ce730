#pragma once
/// @file
/// The two kinds of error.
/// - InputError: the user's file or argument is wrong. It says where (file, line, column, key),
///   what was found and what is accepted. Exit code 2.
/// - WB_CHECK: a broken internal invariant, a programmer error. Stays on in release builds and
///   throws InternalError. Exit code 3.

#include <stdexcept>
#include <string>

namespace wb {

/// Where in an input file a value came from; line and column are 1-based, 0 when unknown.
struct SourceLocation {
  std::string file;  ///< path as the user gave it
  int line = 0;      ///< 1-based line, 0 if unknown
  int column = 0;    ///< 1-based column, 0 if unknown
  std::string key;   ///< dotted key, e.g. "road.grade_pct"; empty if not a key
};

/// Bad input from the user: a file, a value, an argument.
class InputError : public std::runtime_error {
 public:
  /// An error with no location (e.g. a command-line argument).
  explicit InputError(const std::string& message);
  /// An error at a location in a file; the message is prefixed "file:line:column: key: ".
  InputError(const SourceLocation& where, const std::string& message);
  /// The location given at construction (empty file when there was none).
  const SourceLocation& where() const { return where_; }

 private:
  SourceLocation where_;
};

/// A broken internal invariant: a bug in weighbridge, not in the user's input.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Writing an output failed (disk full, permissions changed under us): a runtime failure, exit 3.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run that cannot go on (solver failure, NaN state). Recorded as a failed run, not fatal to a study.
class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Formats "file:line:column: key: " for a location (parts that are unknown are left out).
std::string format_location(const SourceLocation& where);

/// Throws InputError(what) unless `condition` holds: for options and values a user gave.
inline void require_input(bool condition, const std::string& what) {
  if (!condition) throw InputError(what);
}

/// Throws InternalError for a failed WB_CHECK (use the macro, which adds the place).
[[noreturn]] void fail_check(const char* condition, const char* file, int line, const std::string& what);

}  // namespace wb

/// An invariant that stays checked in release builds .
#define WB_CHECK(condition, what)                                   \
  do {                                                              \
    if (!(condition)) ::wb::fail_check(#condition, __FILE__, __LINE__, (what)); \
  } while (false)
