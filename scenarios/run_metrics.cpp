#include "scenarios/run_metrics.hpp"

#include "core/units.hpp"

namespace wb {

const std::vector<MetricField>& metric_fields() {
  static const std::vector<MetricField> fields = {
      {"final_mass_error_pct", &EstimatorMetrics::final_mass_error_pct, "mass error at the end of the run, signed [%]"},
      {"rms_mass_error_pct", &EstimatorMetrics::rms_mass_error_pct, "RMS mass error over valid scored ticks [%]"},
      {"time_to_5pct_s", &EstimatorMetrics::time_to_5pct_s,
       "time from which the estimate stays valid within ±5 % to the end [s]; NaN if it never does"},
      {"share_within_10pct", &EstimatorMetrics::share_within_10pct, "share of scored time valid within ±10 % [0-1]"},
      {"grade_rms_error_deg", &EstimatorMetrics::grade_rms_error_deg, "RMS grade error over valid scored ticks [deg]"},
      {"valid_share", &EstimatorMetrics::valid_share, "share of scored time with a valid estimate [0-1]"},
  };
  return fields;
}

void MetricsAccumulator::add(const TruthSample& truth, const Estimate& estimate) {
  const bool valid = estimate.valid && std::isfinite(estimate.mass_kg);
  const double error_pct = valid ? (estimate.mass_kg - truth.mass_kg) / truth.mass_kg * 100.0 : std::nan("");
  last_error_pct_ = error_pct;
  const bool inside_5 = valid && std::abs(error_pct) <= 5.0;
  if (inside_5 && !inside_5_now_) entered_5_s_ = truth.t_s;  // entered (again) at this tick
  inside_5_now_ = inside_5;
  if (truth.t_s < options_.score_after_s) return;
  ++scored_;
  if (!valid) return;
  ++valid_;
  sum_sq_mass_ += error_pct * error_pct;
  if (std::abs(error_pct) <= 10.0) ++within_10_;
  if (std::isfinite(estimate.grade_rad)) {
    const double grade_error_deg = (estimate.grade_rad - truth.grade_rad) / kDegToRad;
    sum_sq_grade_ += grade_error_deg * grade_error_deg;
    ++grade_count_;
  }
}

EstimatorMetrics MetricsAccumulator::result() const {
  EstimatorMetrics m;
  m.final_mass_error_pct = last_error_pct_;
  if (valid_ > 0) m.rms_mass_error_pct = std::sqrt(sum_sq_mass_ / static_cast<double>(valid_));
  if (inside_5_now_) m.time_to_5pct_s = entered_5_s_;
  if (scored_ > 0) {
    m.share_within_10pct = static_cast<double>(within_10_) / static_cast<double>(scored_);
    m.valid_share = static_cast<double>(valid_) / static_cast<double>(scored_);
  }
  if (grade_count_ > 0) m.grade_rms_error_deg = std::sqrt(sum_sq_grade_ / static_cast<double>(grade_count_));
  return m;
}

}  // namespace wb
