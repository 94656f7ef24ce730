#include "scenarios/run_metrics.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "core/units.hpp"

namespace wb {
namespace {

TruthSample truth_at(double t) {
  TruthSample s;
  s.t_s = t;
  s.mass_kg = 10000.0;
  s.grade_rad = 0.01;
  return s;
}

Estimate estimate(double mass, double grade, bool valid = true) {
  Estimate e;
  e.mass_kg = {mass, std::nan(""), valid};
  e.grade_rad = {grade, std::nan(""), valid};
  return e;
}

}  // namespace

TEST_CASE("metrics against a hand calculation", "[scenarios]") {
  MetricsOptions options;
  options.score_after_s = 10.0;
  MetricsAccumulator m(options);
  // 0-9 s: invalid (not scored anyway); 10-19 s: +20 %; 20-29 s: +8 %; 30-39 s: -3 %; 40 s: -2 %.
  for (int t = 0; t < 10; ++t) m.add(truth_at(t), estimate(0.0, 0.0, false));
  for (int t = 10; t < 20; ++t) m.add(truth_at(t), estimate(12000.0, 0.01 + 1.0 * kDegToRad));
  for (int t = 20; t < 30; ++t) m.add(truth_at(t), estimate(10800.0, 0.01));
  for (int t = 30; t < 40; ++t) m.add(truth_at(t), estimate(9700.0, 0.01));
  m.add(truth_at(40), estimate(9800.0, 0.01));
  const EstimatorMetrics r = m.result();
  CHECK(r.final_mass_error_pct == Approx(-2.0));
  const double mean_sq = (10 * 400.0 + 10 * 64.0 + 10 * 9.0 + 4.0) / 31.0;
  CHECK(r.rms_mass_error_pct == Approx(std::sqrt(mean_sq)));
  CHECK(r.mean_abs_mass_error_pct == Approx((10 * 20.0 + 10 * 8.0 + 10 * 3.0 + 2.0) / 31.0));
  CHECK(r.time_to_5pct_s == Approx(30.0));  // inside ±5 % from the tick at 30 s to the end
  CHECK(r.share_within_10pct == Approx(21.0 / 31.0));
  CHECK(r.grade_rms_error_deg == Approx(std::sqrt(10.0 / 31.0)));
  CHECK(r.valid_share == Approx(1.0));
}

TEST_CASE("an estimate that ends outside ±5 % has no time to 5 %, invalid ticks count as outside", "[scenarios]") {
  MetricsAccumulator m(MetricsOptions{});
  for (int t = 0; t < 10; ++t) m.add(truth_at(t), estimate(10000.0, 0.01));
  for (int t = 10; t < 20; ++t) m.add(truth_at(t), estimate(10000.0, 0.01, false));
  const EstimatorMetrics r = m.result();
  CHECK(std::isnan(r.time_to_5pct_s));
  CHECK(std::isnan(r.final_mass_error_pct));
  CHECK(r.share_within_10pct == Approx(0.5));
  CHECK(r.valid_share == Approx(0.5));
}

TEST_CASE("ticks without a true grade are left out of the grade error only", "[scenarios]") {
  // A replay's grade reference covering 10-19 s of a 0-29 s log: the grade is scored there alone,
  // the mass over every tick.
  MetricsAccumulator m(MetricsOptions{});
  for (int t = 0; t < 30; ++t) {
    TruthSample truth = truth_at(t);
    if (t < 10 || t >= 20) truth.grade_rad = std::nan("");
    m.add(truth, estimate(t < 20 ? 10500.0 : 11000.0, 0.01 + (t < 10 ? 5.0 : 2.0) * kDegToRad));
  }
  const EstimatorMetrics r = m.result();
  CHECK(r.grade_rms_error_deg == Approx(2.0));
  CHECK(r.rms_mass_error_pct == Approx(std::sqrt((20 * 25.0 + 10 * 100.0) / 30.0)));
  CHECK(r.valid_share == Approx(1.0));
  CHECK(r.nan_reasons.count("grade_rms_error_deg") == 0);

  MetricsAccumulator none(MetricsOptions{});
  TruthSample no_grade = truth_at(1.0);
  no_grade.grade_rad = std::nan("");
  none.add(no_grade, estimate(10000.0, 0.01));
  CHECK(std::isnan(none.result().grade_rms_error_deg));
  CHECK(none.result().nan_reasons.at("grade_rms_error_deg") == "no true grade on the valid scored ticks (no grade reference there)");
  MetricsAccumulator no_estimate(MetricsOptions{});
  no_estimate.add(truth_at(1.0), estimate(10000.0, std::nan("")));
  CHECK(no_estimate.result().nan_reasons.at("grade_rms_error_deg") == "the estimator gives no grade");
}

TEST_CASE("the rolling-resistance error and the NEES against a hand calculation", "[scenarios]") {
  // C_r true 0.008; estimated 0.009 for 10 ticks, then 0.006 for 10: RMS √((10·1e-6 + 10·4e-6)/20).
  // Mass variance (100 kg)²: errors of +100 kg then −300 kg give NEES (10·1 + 10·9)/20 = 5.
  MetricsAccumulator m(MetricsOptions{});
  for (int t = 0; t < 20; ++t) {
    TruthSample truth = truth_at(t);
    truth.rolling_resistance_coeff = 0.008;
    Estimate e = estimate(t < 10 ? 10100.0 : 9700.0, 0.01);
    e.mass_kg.variance = 100.0 * 100.0;
    e.rolling_resistance_coeff = {t < 10 ? 0.009 : 0.006, std::nan(""), true};
    m.add(truth, e);
  }
  const EstimatorMetrics r = m.result();
  CHECK(r.rolling_resistance_rms_error == Approx(std::sqrt((10 * 1e-6 + 10 * 4e-6) / 20.0)));
  CHECK(r.final_rolling_resistance_error == Approx(-0.002));
  CHECK(r.mass_nees == Approx(5.0));
  CHECK(std::isnan(r.grade_nees));  // no grade variance
  CHECK(r.nan_reasons.at("grade_nees") == "the estimator reports no variance");
  CHECK(r.nan_reasons.count("rolling_resistance_rms_error") == 0);
  CHECK(r.nan_reasons.count("mass_nees") == 0);
}

}  // namespace wb
