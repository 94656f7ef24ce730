#pragma once
/// @file
/// Accuracy of one estimator in one run, accumulated tick by tick against the truth (no traces kept).
///
/// Scored window: t ≥ metrics.score_after_s to the end of the run. Errors are relative to the true
/// mass: e = (m̂ − m)/m·100 %. A tick whose estimate is not valid counts as outside every band.
/// time_to_5pct_s counts from the start of the run, whatever the scored window: it says how long an
/// estimator takes, not how it does once scored. Every metric that is NaN comes with its reason.
/// A tick whose truth grade is NaN (a replay without a grade reference, or outside the reference's
/// rows) is left out of the grade error only; it counts for every mass metric. A change of the true
/// mass (a payload event) is scored against the new mass from its tick on, and timed: how long the
/// estimate takes to settle within ±5 % of it.

#include <cmath>
#include <map>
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
  double mean_abs_mass_error_pct = std::nan("");  ///< mean of |e| over the same ticks [%] (the shuttle thesis's figure of merit)
  double time_to_5pct_s = std::nan("");        ///< first time after which the estimate stays valid and |e| ≤ 5 % [s]
  double share_within_10pct = 0.0;             ///< share of scored ticks valid with |e| ≤ 10 % [0, 1]
  double grade_rms_error_deg = std::nan("");   ///< RMS grade error over valid scored ticks [deg]
  double valid_share = 0.0;                    ///< share of scored ticks with a valid mass estimate [0, 1]
  double rolling_resistance_rms_error = std::nan("");    ///< RMS C_r error over its valid scored ticks [-]
  double final_rolling_resistance_error = std::nan("");  ///< C_r error at the end of the run [-], signed
  double mass_nees = std::nan("");  ///< mean (m̂ − m)²/σ² over valid scored ticks with a variance [-]; 1 if consistent
  double grade_nees = std::nan("");               ///< the same for the grade [-]
  double rolling_resistance_nees = std::nan("");  ///< the same for C_r [-]
  /// Per change of the true mass (a payload event), in time order: the time from the change until
  /// the estimate stays valid within ±5 % of the new mass, up to the next change or the end [s];
  /// NaN if it is not there by then.
  std::vector<double> reconverge_5pct_s;
  /// For each metric that is NaN, why ("never valid", "not valid at the end", ...), by metric name.
  std::map<std::string, std::string> nan_reasons;
};

/// Which way a metric gets better, for regression checks.
enum class Better {
  kSmallerMagnitude,  ///< an error with a sign: nearer 0
  kSmaller,           ///< a time or an RMS: lower
  kLarger,            ///< a share: higher
  kNearerOne,         ///< a NEES: nearer 1 (by its logarithm)
};

/// One metric's name, unit and meaning, for writing tables and docs from one list.
struct MetricField {
  const char* name;                   ///< column name, with unit suffix
  double EstimatorMetrics::*member;   ///< where it is stored
  const char* doc;                    ///< one line
  Better better;                      ///< which way is better
  double tolerance;                   ///< default change a regression check lets pass, in its unit
};

/// Every metric, in column order.
const std::vector<MetricField>& metric_fields();
/// The metric called `name`, or nullptr.
const MetricField* find_metric(const std::string& name);
/// How bad a value of a metric is, 0 the best, by its direction: |x| for a signed error, x for an
/// RMS or a time, 1 − x for a share, |ln x| for a NEES (100× too cautious as bad as 100× over-
/// confident). NaN for NaN.
double badness(Better better, double value);

/// One estimated quantity scored over the valid scored ticks: RMS error (in `unit`s) and NEES.
struct QuantityScore {
  bool reported = false;      ///< a finite value at any tick, valid or not
  bool has_variance = false;  ///< a finite variance at any tick
  long estimated = 0;     ///< valid scored ticks
  long count = 0;         ///< ... with a truth
  double sum_sq = 0.0;    ///< Σ (error/unit)²
  long nees_count = 0;    ///< ... with a variance
  double nees_sum = 0.0;  ///< Σ error²/variance
  /// Notes what the estimator reports at any tick, scored or not.
  void note(const EstimatedQuantity& estimate);
  /// Adds a scored tick; an invalid estimate or a NaN truth adds nothing to the errors.
  void add(const EstimatedQuantity& estimate, double truth, double unit);
  /// RMS error [unit], NaN with no tick scored.
  double rms() const { return count > 0 ? std::sqrt(sum_sq / static_cast<double>(count)) : std::nan(""); }
  /// Mean NEES, NaN with no variance reported.
  double nees() const { return nees_count > 0 ? nees_sum / static_cast<double>(nees_count) : std::nan(""); }
};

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
  QuantityScore mass_;  // its NEES (its % errors are below)
  QuantityScore grade_;
  QuantityScore rolling_resistance_;
  double sum_sq_mass_ = 0.0;
  double sum_abs_mass_ = 0.0;
  double last_error_pct_ = std::nan("");
  double last_rr_error_ = std::nan("");
  double entered_5_s_ = 0.0;  // first tick of the current stretch valid and within ±5 %
  bool inside_5_now_ = false;
  bool ever_valid_ = false;
  double last_mass_kg_ = std::nan("");  // the truth's mass at the tick before
  double changed_s_ = std::nan("");     // when the true mass last changed (NaN: never)
  std::vector<double> reconverge_s_;    // of the changes before the last
  double reconverge_since_change() const;  // of the last change, as things stand
};

/// How the vehicle drove its cycle: what a NaN metric may owe to the plant rather than the estimator.
struct DrivingSummary {
  double distance_m = 0.0;        ///< distance the vehicle drove [m]
  double cycle_distance_m = 0.0;  ///< distance the cycle's target speed covers over the run [m]
  double startable_grade_pct = std::nan("");  ///< steepest grade the vehicle can start on in first gear [%]
  double start_grade_pct = 0.0;   ///< the road's grade where the vehicle stood at the start [%]
  double full_load_s = 0.0;       ///< time the driver wanted more than full pedal gives, in gear [s]
};

/// Share of its cycle's distance below which a run "did not follow the cycle" [-].
inline constexpr double kFollowedCycleShare = 0.9;

/// Gives each NaN reason of `metrics` the run's context: "did not move" (with the grade it could not
/// start on) replaces the estimator's reason; a vehicle that fell behind its cycle is said so.
void add_driving_context(EstimatorMetrics& metrics, const DrivingSummary& driving);

}  // namespace wb
