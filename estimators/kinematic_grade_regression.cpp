#include "estimators/kinematic_grade_regression.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/units.hpp"

namespace wb {
namespace {

constexpr double kGapPeriods = 2.5;  // a frame later than this many periods starts afresh


}  // namespace

LongitudinalRegression::Options KinematicGradeRegression::Options::thesis_regression() {
  LongitudinalRegression::Options r;
  r.filter_cutoff_hz = 4.0;          // [Shuttle 2024] §3.7: 2nd-order, 4 Hz
  r.speed_period_s = 0.02;           // the shuttle's wheel-based speed, 20 ms (Table 2.4)
  r.min_speed_mps = 40.0 * kKmhToMps;  // §3.6: above 40 km/h
  r.settle_s = 0.0;                  // §3.6: updates from the moment the speed passes 40 km/h
  return r;
}

void KinematicGradeRegression::Options::validate() const {
  regression.validate();
  require_input(std::isfinite(accel_period_s) && accel_period_s > 0.0,
                "kinematic grade: accel_period_s = " + std::to_string(accel_period_s) + " must be > 0");
  require_input(regression.filter_cutoff_hz < 0.5 / accel_period_s,
                "kinematic grade: filter_cutoff_hz = " + std::to_string(regression.filter_cutoff_hz) +
                    " must be below the accelerometer's Nyquist frequency 0.5/accel_period_s = " +
                    std::to_string(0.5 / accel_period_s) + " Hz");
  require_input(std::isfinite(rolling_resistance_per_kmh) && rolling_resistance_per_kmh >= 0.0 &&
                    rolling_resistance_per_kmh <= 0.1,
                "kinematic grade: rolling_resistance_per_kmh = " + std::to_string(rolling_resistance_per_kmh) +
                    " is outside [0, 0.1]");
}

KinematicGradeRegression::KinematicGradeRegression(const NominalVehicle& vehicle, const SignalSet& signals,
                                                   const Options& options)
    : options_((options.validate(), options)),
      rolling_resistance_(vehicle.rolling_resistance_coeff),
      regression_(vehicle, signals, options.regression),
      accel_(signals.require(bus_signal::kLongitudinalAccel)),
      accel_filter_(options.regression.filter_cutoff_hz, options.accel_period_s) {}

bool KinematicGradeRegression::update(double t_s, const SignalSnapshot& signals) {
  const SignalValue& f = signals.get(accel_);
  if (f.count != n_accel_) {
    n_accel_ = f.count;
    on_accel(f.t_s, f.value);
  }
  if (!regression_.update(t_s, signals)) return false;
  if (!pending_) return false;
  const RegressionSample& s = regression_.sample();
  pending_ = false;
  // the interval that closes next; a later one (speed frames lost) no longer describes the frame
  if (s.t_s < pending_t_s_ || s.t_s - pending_t_s_ > kGapPeriods * options_.regression.speed_period_s) return false;
  pair(s);
  produced_ = true;
  return true;
}

bool KinematicGradeRegression::fresh(double t_s) const {
  return produced_ && t_s - sample_.t_s <= kGapPeriods * options_.accel_period_s;
}

double KinematicGradeRegression::torque_form_scale(const NominalVehicle& vehicle) {
  const int top = vehicle.gear_count();
  const double c = vehicle.wheel_radius_m / (vehicle.overall_ratio(top) * vehicle.driveline_efficiency(top));
  return c * c;
}

void KinematicGradeRegression::on_accel(double t_s, double f) {
  const bool gap = have_accel_ && t_s - accel_t_s_ > kGapPeriods * options_.accel_period_s;
  if (!std::isfinite(f) || gap) {
    ++accel_restarts_;
    accel_filter_.clear();  // a NaN must never enter the filter; after a gap it starts afresh
    pending_ = false;
  }
  have_accel_ = std::isfinite(f);
  if (!have_accel_) return;
  accel_t_s_ = t_s;
  pending_f_ = accel_filter_.step(f);
  pending_t_s_ = t_s;
  pending_ = true;
}

void KinematicGradeRegression::pair(const RegressionSample& s) {
  const double f = pending_f_;
  const double a = s.accel_mps2;
  const double sin_grade = std::clamp((f - a) / kGravity, -1.0, 1.0);
  const double rolling = rolling_resistance_ * (1.0 + options_.rolling_resistance_per_kmh * s.speed_mps / kKmhToMps);
  sample_.t_s = pending_t_s_;
  sample_.speed_mps = s.speed_mps;
  sample_.specific_force_mps2 = f;
  sample_.accel_mps2 = a;
  sample_.grade_rad = std::asin(sin_grade);
  sample_.regressor_mps2 = f + rolling * kGravity * std::sqrt(1.0 - sin_grade * sin_grade);
  sample_.output_n = s.force_n - s.reflected_mass_kg * a;
  sample_.accept = s.accept;
}

}  // namespace wb
