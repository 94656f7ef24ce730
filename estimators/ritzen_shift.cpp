#include "estimators/ritzen_shift.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "core/error.hpp"
#include "core/units.hpp"
#include "estimators/estimator_registry.hpp"
#include "estimators/line_fit.hpp"

namespace wb {

namespace {

void check(bool ok, const char* key, double value, const char* range) {
  require_input(ok, std::string("ritzen_shift: ") + key + " = " + std::to_string(value) + " is outside " + range);
}

bool non_negative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

void RitzenShiftOptions::validate() const {
  line.validate();
  check(non_negative(gear_validity_s), "gear_validity_s", gear_validity_s, "[0, inf)");
  check(std::isfinite(window_a_s) && window_a_s >= 2.0 * line.sample_period_s, "window_a_s", window_a_s,
        "[2·sample_period_s, inf)");
  check(non_negative(guard_a_s), "guard_a_s", guard_a_s, "[0, inf)");
  check(non_negative(settle_b_s), "settle_b_s", settle_b_s, "[0, inf)");
  check(non_negative(guard_b_s), "guard_b_s", guard_b_s, "[0, inf)");
  check(std::isfinite(min_window_b_s) && min_window_b_s >= line.sample_period_s, "min_window_b_s", min_window_b_s,
        "[sample_period_s, inf)");
  check(std::isfinite(max_window_b_s) && max_window_b_s >= min_window_b_s, "max_window_b_s", max_window_b_s,
        "[min_window_b_s, inf)");
  check(std::isfinite(min_accel_diff_mps2) && min_accel_diff_mps2 > 0.0, "min_accel_diff_mps2", min_accel_diff_mps2,
        "(0, inf)");
  check(window_events >= 3, "window_events", window_events, "[3, inf)");
  check(min_events >= 3 && min_events <= window_events, "min_events", min_events, "[3, window_events]");
  check(non_negative(grade_hold_s), "grade_hold_s", grade_hold_s, "[0, inf)");
}

RitzenShift::RitzenShift(std::string name, const NominalVehicle& vehicle, const SignalSet& signals,
                         const RitzenShiftOptions& options)
    : name_(std::move(name)),
      options_((options.validate(), options)),
      vehicle_(vehicle),
      line_(vehicle, signals, options.line),
      masses_(static_cast<std::size_t>(options.window_events)) {
  const double h = options_.line.sample_period_s;
  history_.resize(static_cast<std::size_t>(std::ceil((options_.window_a_s + options_.guard_a_s) / h)) + 4);
  neutral_.reserve(static_cast<std::size_t>(std::ceil((options_.settle_b_s + options_.max_window_b_s) / h)) + 4);
}

void RitzenShift::update(double t_s, const SignalSnapshot& signals) {
  line_.update(t_s, signals);
  for (const LinePoint& p : line_.points()) on_point(p);
  if (estimate_.grade_rad.valid && t_s - last_event_s_ > options_.grade_hold_s) estimate_.grade_rad.valid = false;
}

void RitzenShift::on_point(const LinePoint& p) {
  ++diagnostics_.points;
  if (was_engaged_ && !p.engaged) on_disengaged(p.t_s);
  was_engaged_ = p.engaged;
  if (in_neutral_) {
    if (p.engaged || !p.usable || p.t_s - t_disengaged_s_ >= options_.settle_b_s + options_.max_window_b_s) {
      close_neutral();
    } else {
      neutral_.push_back(Sample{p.t_s, p.x, p.y, 0.0, 0, true});
    }
  }
  const bool ok = p.usable && p.engaged && p.validity_s >= options_.gear_validity_s && p.net_torque_nm > 0.0;
  history_[(history_head_ + history_size_) % history_.size()] = Sample{p.t_s, p.x, p.y, p.net_torque_nm, p.gear, ok};
  if (history_size_ < history_.size()) {
    ++history_size_;
  } else {
    history_head_ = (history_head_ + 1) % history_.size();
  }
}

void RitzenShift::on_disengaged(double t_d) {
  ++diagnostics_.disengagements;
  if (in_neutral_) close_neutral();
  const double h = options_.line.sample_period_s;
  const double to = t_d - options_.guard_a_s;
  const double from = to - options_.window_a_s;
  LineFit a;
  double torque_sum = 0.0;
  int gear = 0;
  bool clean = true;
  for (std::size_t i = 0; i < history_size_; ++i) {
    const Sample& s = history_[(history_head_ + i) % history_.size()];
    if (s.t_s < from - 0.5 * h || s.t_s >= to - 0.5 * h) continue;
    if (!s.ok || (gear != 0 && s.gear != gear)) clean = false;
    gear = s.gear;
    a.add(s.x, s.y);
    torque_sum += s.torque_nm;
  }
  // every grid instant of the window must be there (none lost to a hole in the data)
  const auto expected = static_cast<std::size_t>(std::lround(options_.window_a_s / h));
  if (!clean || a.count() + 1 < expected) {
    ++diagnostics_.no_point_a;
    return;
  }
  in_neutral_ = true;
  t_disengaged_s_ = t_d;
  neutral_.clear();
  pending_ = ShiftEvent{};
  pending_.t_s = t_d;
  pending_.gear = gear;
  pending_.x_a = a.mean_x();
  pending_.y_a = a.mean_y();
  pending_.torque_a_nm = a.count() > 0 ? torque_sum / static_cast<double>(a.count()) : 0.0;
}

void RitzenShift::close_neutral() {
  in_neutral_ = false;
  if (neutral_.empty()) {
    ++diagnostics_.short_b;
    return;
  }
  const double from = t_disengaged_s_ + options_.settle_b_s;
  const double to = neutral_.back().t_s - options_.guard_b_s;
  LineFit b;
  for (const Sample& s : neutral_) {
    if (s.t_s >= from && s.t_s <= to) b.add(s.x, s.y);
  }
  neutral_.clear();
  const double h = options_.line.sample_period_s;
  if (static_cast<double>(b.count()) * h < options_.min_window_b_s - 0.5 * h) {
    ++diagnostics_.short_b;
    return;
  }
  ShiftEvent e = pending_;
  e.x_b = b.mean_x();
  e.y_b = b.mean_y();
  e.window_b_s = static_cast<double>(b.count()) * h;
  const double r = vehicle_.wheel_radius_m;
  if ((e.x_a - e.x_b) * r < options_.min_accel_diff_mps2) {
    ++diagnostics_.small_contrast;
    return;
  }
  LineFit line;  // the line through A and B
  line.add(e.x_a, e.y_a);
  line.add(e.x_b, e.y_b);
  e.mass_kg = (line.slope() - vehicle_.wheel_inertia_kgm2) / (r * r);
  if (!(e.mass_kg >= 0.5 * vehicle_.unladen_mass_kg && e.mass_kg <= 2.0 * vehicle_.max_mass_kg)) {
    ++diagnostics_.implausible;
    return;
  }
  // sin θ = l/(m·g·r_w) − C_r: the erratum of the file comment
  const double sin_grade = line.intercept() / (e.mass_kg * kGravity * r) - vehicle_.rolling_resistance_coeff;
  e.grade_rad = std::asin(std::clamp(sin_grade, -1.0, 1.0));
  accept(e);
}

void RitzenShift::accept(const ShiftEvent& e) {
  ++diagnostics_.events;
  diagnostics_.last = e;
  events_.push_back(e);
  masses_.push(e.mass_kg);
  last_event_s_ = e.t_s;
  estimate_.mass_kg.value = masses_.mean();
  estimate_.mass_kg.variance = masses_.variance();
  estimate_.mass_kg.valid = masses_.size() >= static_cast<std::size_t>(options_.min_events) &&
                            std::isfinite(estimate_.mass_kg.value);
  estimate_.grade_rad.value = e.grade_rad;
  estimate_.grade_rad.valid = estimate_.mass_kg.valid;
}

namespace {

std::vector<ParameterSpec> shift_parameters() {
  const RitzenShiftOptions d;
  std::vector<ParameterSpec> p = WheelTorqueLine::Options::parameter_specs(d.line);
  p.push_back(ParameterSpec::number("gear_validity_s", d.gear_validity_s, 0.0, 60.0,
                                    "the gear must have been engaged this long before point A [s] (thesis 5.4)"));
  p.push_back(ParameterSpec::number("window_a_s", d.window_a_s, 0.02, 10.0, "length of the pre-shift window A [s]"));
  p.push_back(ParameterSpec::number("guard_a_s", d.guard_a_s, 0.0, 2.0,
                                    "window A ends this long before the disengagement is seen [s]"));
  p.push_back(ParameterSpec::number("settle_b_s", d.settle_b_s, 0.0, 5.0,
                                    "window B starts this long after the disengagement (ringing) [s]"));
  p.push_back(ParameterSpec::number("guard_b_s", d.guard_b_s, 0.0, 2.0,
                                    "window B ends this long before the re-engagement is seen [s]"));
  p.push_back(ParameterSpec::number("min_window_b_s", d.min_window_b_s, 0.01, 10.0, "shortest usable window B [s]"));
  p.push_back(ParameterSpec::number("max_window_b_s", d.max_window_b_s, 0.01, 60.0, "longest window B [s]"));
  p.push_back(ParameterSpec::number("min_accel_diff_mps2", d.min_accel_diff_mps2, 0.001, 10.0,
                                    "least acceleration difference between A and B [m/s^2]"));
  p.push_back(ParameterSpec::integer("window_events", d.window_events, 3, 1000,
                                     "events in the trimmed-mean window (thesis ch. 6: 15)"));
  p.push_back(ParameterSpec::integer("min_events", d.min_events, 3, 1000,
                                     "events before the mass is valid, at most window_events"));
  p.push_back(ParameterSpec::number("grade_hold_s", d.grade_hold_s, 0.0, 3600.0,
                                    "an event's grade is valid this long after it [s]"));
  return p;
}

std::unique_ptr<Estimator> make_ritzen_shift(const EstimatorContext& c) {
  const EstimatorParameters& p = c.parameters;
  RitzenShiftOptions o;
  o.line = WheelTorqueLine::Options::from_parameters(p);
  o.gear_validity_s = p.number("gear_validity_s");
  o.window_a_s = p.number("window_a_s");
  o.guard_a_s = p.number("guard_a_s");
  o.settle_b_s = p.number("settle_b_s");
  o.guard_b_s = p.number("guard_b_s");
  o.min_window_b_s = p.number("min_window_b_s");
  o.max_window_b_s = p.number("max_window_b_s");
  o.min_accel_diff_mps2 = p.number("min_accel_diff_mps2");
  o.window_events = static_cast<int>(p.integer("window_events"));
  o.min_events = static_cast<int>(p.integer("min_events"));
  o.grade_hold_s = p.number("grade_hold_s");
  return std::make_unique<RitzenShift>(c.name, c.vehicle, c.signals, o);
}

const EstimatorRegistration kRegistration{EstimatorInfo{
    "ritzen_shift",
    "mass and grade from the points before and during a gear shift, 15-event trimmed mean (Ritzen 1998, 4.2)",
    {{bus_signal::kFrontAxleSpeed, bus_signal::kOutputShaftSpeed, bus_signal::kWheelSpeed},
     {bus_signal::kActualEngineTorque},
     {bus_signal::kCurrentGear}},
    shift_parameters(),
    make_ritzen_shift}};

}  // namespace

}  // namespace wb
