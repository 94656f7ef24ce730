#include "scenarios/run_metrics.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "core/units.hpp"

namespace wb {

const std::vector<MetricField>& metric_fields() {
  // Tolerances: half a percent of mass, 30 s, two points of a share, 0.05°, 5e-4 of C_r, 0.5 of a
  // NEES's logarithm (a factor of 1.65).
  using B = Better;
  static const std::vector<MetricField> fields = {
      {"final_mass_error_pct", &EstimatorMetrics::final_mass_error_pct, "mass error at the end of the run, signed [%]",
       B::kSmallerMagnitude, 0.5},
      {"rms_mass_error_pct", &EstimatorMetrics::rms_mass_error_pct, "RMS mass error over valid scored ticks [%]", B::kSmaller, 0.5},
      {"mean_abs_mass_error_pct", &EstimatorMetrics::mean_abs_mass_error_pct,
       "mean absolute mass error over valid scored ticks [%]", B::kSmaller, 0.5},
      {"time_to_5pct_s", &EstimatorMetrics::time_to_5pct_s,
       "time from which the estimate stays valid within ±5 % to the end [s]; NaN if it never does", B::kSmaller, 30.0},
      {"share_within_10pct", &EstimatorMetrics::share_within_10pct, "share of scored time valid within ±10 % [0-1]", B::kLarger, 0.02},
      {"grade_rms_error_deg", &EstimatorMetrics::grade_rms_error_deg, "RMS grade error over valid scored ticks [deg]", B::kSmaller, 0.05},
      {"valid_share", &EstimatorMetrics::valid_share, "share of scored time with a valid mass estimate [0-1]", B::kLarger, 0.02},
      {"rolling_resistance_rms_error", &EstimatorMetrics::rolling_resistance_rms_error,
       "RMS error of the rolling-resistance coefficient over its valid scored ticks [-]", B::kSmaller, 5e-4},
      {"final_rolling_resistance_error", &EstimatorMetrics::final_rolling_resistance_error,
       "rolling-resistance coefficient error at the end of the run, signed [-]", B::kSmallerMagnitude, 5e-4},
      {"mass_nees", &EstimatorMetrics::mass_nees,
       "mean normalised estimation error squared of the mass, (m̂ − m)²/σ², over valid scored ticks with a variance [-]; 1 if consistent",
       B::kNearerOne, 0.5},
      {"grade_nees", &EstimatorMetrics::grade_nees, "mean normalised estimation error squared of the grade [-]", B::kNearerOne, 0.5},
      {"rolling_resistance_nees", &EstimatorMetrics::rolling_resistance_nees,
       "mean normalised estimation error squared of the rolling-resistance coefficient [-]", B::kNearerOne, 0.5},
  };
  return fields;
}

const MetricField* find_metric(const std::string& name) {
  for (const MetricField& f : metric_fields()) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

double badness(Better better, double value) {
  switch (better) {
    case Better::kSmallerMagnitude: return std::abs(value);
    case Better::kSmaller: return value;
    case Better::kLarger: return 1.0 - value;
    case Better::kNearerOne: return std::abs(std::log(value));
  }
  return std::nan("");
}

double MetricsAccumulator::reconverge_since_change() const {
  return inside_5_now_ ? std::max(0.0, entered_5_s_ - changed_s_) : std::nan("");
}

void QuantityScore::note(const EstimatedQuantity& estimate) {
  reported = reported || std::isfinite(estimate.value);
  has_variance = has_variance || std::isfinite(estimate.variance);
}

void QuantityScore::add(const EstimatedQuantity& estimate, double truth, double unit) {
  if (!estimate.valid || !std::isfinite(estimate.value)) return;
  ++estimated;
  if (!std::isfinite(truth)) return;  // a replay's grade reference may not cover this tick
  const double error = estimate.value - truth;
  sum_sq += (error / unit) * (error / unit);
  ++count;
  if (std::isfinite(estimate.variance) && estimate.variance > 0.0) {
    nees_sum += error * error / estimate.variance;
    ++nees_count;
  }
}

void MetricsAccumulator::add(const TruthSample& truth, const Estimate& estimate) {
  if (std::isfinite(last_mass_kg_) && truth.mass_kg != last_mass_kg_) {
    if (std::isfinite(changed_s_)) reconverge_s_.push_back(reconverge_since_change());
    changed_s_ = truth.t_s;
  }
  last_mass_kg_ = truth.mass_kg;
  const EstimatedQuantity& mass = estimate.mass_kg;
  const bool valid = mass.valid && std::isfinite(mass.value);
  ever_valid_ = ever_valid_ || valid;
  const double error_pct = valid ? (mass.value - truth.mass_kg) / truth.mass_kg * 100.0 : std::nan("");
  last_error_pct_ = error_pct;
  const bool inside_5 = valid && std::abs(error_pct) <= 5.0;
  if (inside_5 && !inside_5_now_) entered_5_s_ = truth.t_s;  // entered (again) at this tick
  inside_5_now_ = inside_5;
  const EstimatedQuantity& rr = estimate.rolling_resistance_coeff;
  last_rr_error_ = rr.valid ? rr.value - truth.rolling_resistance_coeff : std::nan("");
  mass_.note(mass);
  grade_.note(estimate.grade_rad);
  rolling_resistance_.note(rr);
  if (truth.t_s < options_.score_after_s) return;
  ++scored_;
  mass_.add(mass, truth.mass_kg, 1.0);
  grade_.add(estimate.grade_rad, truth.grade_rad, kDegToRad);
  rolling_resistance_.add(rr, truth.rolling_resistance_coeff, 1.0);
  if (!valid) return;
  ++valid_;
  sum_sq_mass_ += error_pct * error_pct;
  sum_abs_mass_ += std::abs(error_pct);
  if (std::abs(error_pct) <= 10.0) ++within_10_;
}

EstimatorMetrics MetricsAccumulator::result() const {
  EstimatorMetrics m;
  m.final_mass_error_pct = last_error_pct_;
  if (valid_ > 0) {
    m.rms_mass_error_pct = std::sqrt(sum_sq_mass_ / static_cast<double>(valid_));
    m.mean_abs_mass_error_pct = sum_abs_mass_ / static_cast<double>(valid_);
  }
  if (inside_5_now_) m.time_to_5pct_s = entered_5_s_;
  if (scored_ > 0) {
    m.share_within_10pct = static_cast<double>(within_10_) / static_cast<double>(scored_);
    m.valid_share = static_cast<double>(valid_) / static_cast<double>(scored_);
  }
  m.grade_rms_error_deg = grade_.rms();
  m.rolling_resistance_rms_error = rolling_resistance_.rms();
  m.final_rolling_resistance_error = last_rr_error_;
  m.mass_nees = mass_.nees();
  m.grade_nees = grade_.nees();
  m.rolling_resistance_nees = rolling_resistance_.nees();
  m.reconverge_5pct_s = reconverge_s_;
  if (std::isfinite(changed_s_)) m.reconverge_5pct_s.push_back(reconverge_since_change());
  if (std::any_of(m.reconverge_5pct_s.begin(), m.reconverge_5pct_s.end(), [](double t) { return std::isnan(t); })) {
    m.nan_reasons["reconverge_5pct_s"] = "not valid within ±5 % of the new mass by the next change or the end of the run";
  }
  const bool valid_at_end = std::isfinite(last_error_pct_);
  const std::string never = "never valid";
  const std::string not_scored = ever_valid_ ? "never valid in the scored window (metrics.score_after_s on)" : never;
  if (std::isnan(m.final_mass_error_pct)) m.nan_reasons["final_mass_error_pct"] = ever_valid_ ? "not valid at the end of the run" : never;
  if (std::isnan(m.rms_mass_error_pct)) m.nan_reasons["rms_mass_error_pct"] = not_scored;
  if (std::isnan(m.mean_abs_mass_error_pct)) m.nan_reasons["mean_abs_mass_error_pct"] = not_scored;
  if (std::isnan(m.time_to_5pct_s)) {
    m.nan_reasons["time_to_5pct_s"] =
        !ever_valid_ ? never : !valid_at_end ? "not valid at the end of the run" : "outside ±5 % at the end of the run";
  }
  const auto explain = [&](const char* metric, double value, const std::string& why) {
    if (std::isnan(value)) m.nan_reasons[metric] = why;
  };
  explain("grade_rms_error_deg", m.grade_rms_error_deg,
          !grade_.reported        ? "the estimator gives no grade"
          : grade_.estimated == 0 ? "no valid grade in the scored window"
                                  : "no true grade on the valid scored ticks (no grade reference there)");
  const std::string no_rr = "the estimator gives no rolling resistance";
  explain("rolling_resistance_rms_error", m.rolling_resistance_rms_error,
          !rolling_resistance_.reported        ? no_rr
          : rolling_resistance_.estimated == 0 ? "no valid rolling resistance in the scored window"
                                               : "no true rolling resistance (a replay has none)");
  explain("final_rolling_resistance_error", m.final_rolling_resistance_error,
          !rolling_resistance_.reported ? no_rr : "no valid rolling resistance at the end of the run, or no true one");
  const auto explain_nees = [&](const char* metric, double value, const QuantityScore& q) {
    explain(metric, value, !q.has_variance ? "the estimator reports no variance"
                                           : "no valid estimate with a variance in the scored window");
  };
  explain_nees("mass_nees", m.mass_nees, mass_);
  explain_nees("grade_nees", m.grade_nees, grade_);
  explain_nees("rolling_resistance_nees", m.rolling_resistance_nees, rolling_resistance_);
  return m;
}

void add_driving_context(EstimatorMetrics& metrics, const DrivingSummary& d) {
  if (metrics.nan_reasons.empty()) return;
  std::string context;
  if (d.distance_m < 1.0) {
    context = fmt::format("did not move ({:.1f} m driven)", d.distance_m);
    if (d.start_grade_pct > d.startable_grade_pct) {
      context += fmt::format(": the {:.1f} % grade at the start is steeper than the {:.1f} % it can start on in first gear",
                             d.start_grade_pct, d.startable_grade_pct);
    }
  } else if (d.distance_m < kFollowedCycleShare * d.cycle_distance_m) {
    context = fmt::format("; the vehicle did not follow its cycle ({:.2f} of {:.2f} km driven, {:.0f} s at full load)",
                          d.distance_m / 1e3, d.cycle_distance_m / 1e3, d.full_load_s);
  }
  for (auto& [metric, reason] : metrics.nan_reasons) reason = d.distance_m < 1.0 ? context : reason + context;
}

}  // namespace wb
