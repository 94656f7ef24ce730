#pragma once
/// @file
/// A replay's grade reference: the road grade the vehicle really drove on, against the log's time,
/// so that `weighbridge replay --grade-reference FILE` scores the estimators' grade as a closed-loop
/// run scores it against its truth (docs/replay.md).
///
/// File: CSV, the header `t_s,grade_pct`, then one row per line (the shared format of
/// core/time_series_csv.hpp):
///   t_s          time in the log's own clock [s], the times its frames carry (a real log's epoch
///                seconds work), ≥ 0, strictly increasing;
///   grade_pct    road grade, rise over run × 100 [%], positive uphill, within ±kMaxGradePct.
/// At least one row. Each row's grade becomes an angle, θ_i = atan(grade_pct_i / 100) [rad]; between
/// rows θ is linear in time; before the first row and after the last there is no reference (NaN),
/// and metrics skip those ticks.

#include <cstddef>
#include <istream>
#include <string>
#include <vector>

namespace wb {

/// Road grade against the log's time, linear between rows, NaN outside them.
class GradeReference {
 public:
  /// Steepest grade accepted [%]: 100 % is 45°, beyond anything a wheeled vehicle drives.
  static constexpr double kMaxGradePct = 100.0;

  /// Reads the file at `path`; a missing file is an InputError too.
  static GradeReference load(const std::string& path);
  /// Reads a reference from `in`; `path` names it in messages. Throws InputError "path:line:column:
  /// ..." on a missing or wrong header, a row that is not two numbers, NaN or infinity, a time below 0
  /// or not above the row before, |grade_pct| > kMaxGradePct, or no row at all.
  static GradeReference parse(std::istream& in, const std::string& path);

  /// Grade angle at t [rad], positive uphill: linear between the rows around t, exact at a row,
  /// NaN before the first row, after the last or for a NaN t. Amortised O(1) when t does not decrease
  /// from one call to the next (one remembered segment: not for several threads at once); any t is
  /// answered correctly, an earlier one by a binary search.
  double grade_rad_at(double t_s) const;

  /// Time of the first row [s].
  double start_s() const { return t_s_.front(); }
  /// Time of the last row [s].
  double end_s() const { return t_s_.back(); }
  /// Number of rows.
  std::size_t rows() const { return t_s_.size(); }
  /// The file, as given.
  const std::string& path() const { return path_; }

 private:
  GradeReference(std::string path, std::vector<double> t_s, std::vector<double> grade_rad);

  std::string path_;
  std::vector<double> t_s_;        // row times [s], strictly increasing
  std::vector<double> grade_rad_;  // row grades [rad]
  mutable std::size_t segment_ = 0;  // the last call's segment [t_s_[i], t_s_[i+1]]
};

}  // namespace wb
