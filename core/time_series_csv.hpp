#pragma once
/// @file
/// The reader the CSV series of weighbridge share: a drive cycle (`t_s,speed_kmh`,
/// drivers/drive_cycle.hpp), a replay's grade reference (`t_s,grade_pct`,
/// scenarios/grade_reference.hpp) and a road's elevation (`distance_m,elevation_m`,
/// road_profiles/road_profiles.hpp). It knows the common format; each file kind adds its own ranges.
///
/// Format: a header line, then one row `t_s,VALUE` per line, two numbers, times strictly increasing
/// (messages name the first column as the header does: `t_s`, or `distance_m` for a road's series).
/// A UTF-8 byte-order mark before the header, CRLF line ends, blank lines and spaces around a number
/// are accepted. Every refusal is an InputError "path:line:column: ..." quoting the line with
/// non-printable bytes escaped.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace wb {

/// One row of a time series file, with where it stands.
struct TimeSeriesRow {
  double t_s = 0.0;       ///< the row's time [s]
  double value = 0.0;     ///< the second field, in the file's unit
  int line = 0;           ///< 1-based line of the file
  int value_column = 0;   ///< 1-based column where the second field starts
};

/// A time series as two columns: the times (or distances) and the values, converted.
struct TimeSeriesColumns {
  std::vector<double> t;      ///< the first field of each row
  std::vector<double> value;  ///< the second, through the reader's conversion (to SI)
};

/// A two-column CSV time series format: its header and what a file of it is called in messages.
class TimeSeriesCsv {
 public:
  /// Checks one row before the time order is checked, given the rows accepted before it; throws
  /// InputError (see fail()) to refuse it.
  using RowCheck = std::function<void(const TimeSeriesRow& row, const std::vector<TimeSeriesRow>& before)>;

  /// `header` is the required first line's start, e.g. "t_s,speed_kmh"; `what` names the kind of
  /// file ("drive cycle"); at least `min_rows` rows are required.
  TimeSeriesCsv(std::string header, std::string what, std::size_t min_rows);

  /// The bytes of the file at `path`; InputError "cannot open the WHAT file" if it cannot be read.
  std::string read_file(const std::string& path) const;
  /// The rows of `text` (the file `path`), each passed through `check` first. Throws InputError on
  /// a missing or wrong header, a row that is not two numbers, a time that does not increase
  /// strictly, an empty file or fewer than min_rows rows.
  std::vector<TimeSeriesRow> parse(std::string_view text, const std::string& path, const RowCheck& check) const;

  /// The rows as columns, each value through `convert` (a unit's conversion; none by default).
  static TimeSeriesColumns columns(const std::vector<TimeSeriesRow>& rows, double (*convert)(double) = nullptr);
  /// Throws the InputError "path:line:column: what".
  [[noreturn]] static void fail(const std::string& path, int line, int column, const std::string& what);

 private:
  std::string header_;
  std::string what_;
  std::size_t min_rows_;
};

}  // namespace wb
