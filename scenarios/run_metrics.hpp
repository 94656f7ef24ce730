#pragma once
/// @file
/// Accuracy of one estimator in one run, accumulated tick by tick against the truth (no traces kept).
///
/// Scored window: t ≥ metrics.score_after_s to the end of the run. Errors are relative to the true
/// mass: e = (m̂ − m)/m·100 %. A tick whose estimate is not valid counts as outside every band.

#include <cmath>
#include <string>
#include <vector>

#include "core/truth_sample.hpp"
#include "estimators/estimator.hpp"
#include "scenarios/scenario.hpp"

namespace wb {

/// The metrics of one estimator in one run. NaN where undefined (e.g. never valid).
struct EstimatorMetrics {
  double final_mass_error_pct = std::nan("");  ///< e at the end of the run [%], signed
  double rms_mass_error_pct = std::nan("");    ///< RMS of e over valid ticks of the scored window [%]
  double time_to_5pct_s = std::nan("");        ///< first time after which the estimate stays valid and |e| ≤ 5 % [s]
  double share_within_10pct = 0.0;             ///< share of scored ticks valid with |e| ≤ 10 % [0, 1]
  double grade_rms_error_deg = std::nan("");   ///< RMS grade error over valid scored ticks [deg]
  double valid_share = 0.0;                    ///< share of scored ticks with a valid estimate [0, 1]
};

/// One metric's name, unit and meaning, for writing tables and docs from one list.
struct MetricField {
  const char* name;                   ///< column name, with unit suffix
  double EstimatorMetrics::*member;   ///< where it is stored
  const char* doc;                    ///< one line
};

/// Every metric, in column order.
const std::vector<MetricField>& metric_fields();

/// Accumulates the metrics of one estimator over a run.
class MetricsAccumulator {
 public:
  /// Scores from options.score_after_s on.
  explicit MetricsAccumulator(const MetricsOptions& options) : options_(options) {}
  /// Adds one tick: the truth and the estimate at the same time.
  void add(const TruthSample& truth, const Estimate& estimate);
  /// The metrics so far.
  EstimatorMetrics result() const;

 private:
  MetricsOptions options_;
  long scored_ = 0;
  long valid_ = 0;
  long within_10_ = 0;
  long grade_count_ = 0;
  double sum_sq_mass_ = 0.0;
  double sum_sq_grade_ = 0.0;
  double last_error_pct_ = std::nan("");
  double entered_5_s_ = 0.0;  // first tick of the current stretch valid and within ±5 %
  bool inside_5_now_ = false;
};

}  // namespace wb
