#pragma once
/// @file
/// `weighbridge regress`: a study's summary against a stored baseline, metric by metric.
///
/// The baseline (JSON) holds, per cell and estimator, the mean and the P95 of every metric over the
/// cell's runs, and a tolerance per metric (absolute, in the metric's unit; defaults from
/// metric_fields(), editable). A statistic regresses when it moved by more than its tolerance the
/// way that is worse (MetricField::better), or became NaN; it improved when it moved the other way.
/// A cell of the baseline the study no longer has regresses; a new cell is reported only.

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "montecarlo/study_tables.hpp"

namespace wb {

/// A stored baseline.
struct Baseline {
  std::string study;                          ///< the study it was taken from
  std::map<std::string, double> tolerances;   ///< per metric name [its unit]
  /// per cell (cell_id()) → statistic ("mean_final_mass_error_pct", "p95_...") → value (NaN as null)
  std::map<std::string, std::map<std::string, double>> cells;
};

/// "payload_kg=0, grade_pct=2, truth.rolling_resistance_scale=1.3, estimator=rls_mff"
std::string cell_id(const CellSummary& cell, const std::vector<std::string>& factor_keys);

/// The baseline of a study's summary, with `tolerances` (missing metrics take their defaults).
Baseline make_baseline(const std::string& study, const std::vector<CellSummary>& cells, const std::vector<std::string>& factor_keys,
                       const std::map<std::string, double>& tolerances = {});

/// Reads a baseline file; InputError with the file, line and key for a malformed one.
Baseline read_baseline(const std::string& path);
/// Reads a baseline from JSON text, as if from `path` (for messages).
Baseline parse_baseline(const std::string& text, const std::string& path);
/// Writes a baseline as JSON.
void write_baseline(std::ostream& out, const Baseline& baseline);

/// One statistic compared.
struct StatisticChange {
  std::string cell;       ///< cell_id
  std::string statistic;  ///< e.g. "mean_final_mass_error_pct"
  double baseline = 0.0;  ///< stored value (NaN: none)
  double now = 0.0;       ///< this study's (NaN: none)
  double tolerance = 0.0; ///< allowed change
  enum class Verdict { kSame, kImproved, kRegressed } verdict = Verdict::kSame;
  std::string why;        ///< for a regression or an improvement: what happened
};

/// Every statistic of `baseline` against `now` (missing cells regress), then the new cells.
std::vector<StatisticChange> compare_to_baseline(const Baseline& baseline, const Baseline& now);

/// JUnit XML of a comparison: one test case per statistic, failed where it regressed.
void write_junit(std::ostream& out, const std::string& study, const std::vector<StatisticChange>& changes);

}  // namespace wb
