#include "estimators/ritzen_accel.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "core/error.hpp"
#include "core/units.hpp"
#include "estimators/estimator_registry.hpp"

namespace wb {

namespace {

void check(bool ok, const char* key, double value, const char* range) {
  require_input(ok, std::string("ritzen_accel: ") + key + " = " + std::to_string(value) + " is outside " + range);
}

bool positive(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

void RitzenAccelOptions::validate() const {
  line.validate();
  check(std::isfinite(gear_validity_s) && gear_validity_s >= 0.0, "gear_validity_s", gear_validity_s, "[0, inf)");
  check(positive(window_s), "window_s", window_s, "(0, inf)");
  check(positive(max_break_s), "max_break_s", max_break_s, "(0, inf)");
  check(positive(min_points_s) && min_points_s <= window_s, "min_points_s", min_points_s, "(0, window_s]");
  check(positive(min_accel_spread_mps2), "min_accel_spread_mps2", min_accel_spread_mps2, "(0, inf)");
  check(window_events >= 3, "window_events", window_events, "[3, inf)");
  check(min_events >= 3 && min_events <= window_events, "min_events", min_events, "[3, window_events]");
  check(std::isfinite(grade_hold_s) && grade_hold_s >= 0.0, "grade_hold_s", grade_hold_s, "[0, inf)");
}

RitzenAccel::RitzenAccel(std::string name, const NominalVehicle& vehicle, const SignalSet& signals,
                         const RitzenAccelOptions& options)
    : name_(std::move(name)),
      options_((options.validate(), options)),
      vehicle_(vehicle),
      line_(vehicle, signals, options.line),
      masses_(static_cast<std::size_t>(options.window_events)) {}

void RitzenAccel::update(double t_s, const SignalSnapshot& signals) {
  line_.update(t_s, signals);
  for (const LinePoint& p : line_.points()) on_point(p);
  if (estimate_.grade_rad.valid && t_s - last_fit_s_ > options_.grade_hold_s) estimate_.grade_rad.valid = false;
}

void RitzenAccel::on_point(const LinePoint& p) {
  ++diagnostics_.points;
  if (segment_.count() > 0 &&
      (p.t_s - last_point_s_ > options_.max_break_s || p.t_s - segment_start_s_ > options_.window_s)) {
    close_segment(p.t_s);
  }
  const bool ok = p.usable && p.engaged && p.validity_s >= options_.gear_validity_s && p.net_torque_nm > 0.0;
  if (!ok) return;
  if (segment_.count() == 0) segment_start_s_ = p.t_s;
  segment_.add(p.x, p.y);
  last_point_s_ = p.t_s;
}

void RitzenAccel::close_segment(double t_s) {
  ++diagnostics_.segments;
  const LineFit fit = segment_;
  segment_.clear();
  const double h = options_.line.sample_period_s;
  const double r = vehicle_.wheel_radius_m;
  if (static_cast<double>(fit.count()) * h < options_.min_points_s) {
    ++diagnostics_.short_segments;
    return;
  }
  const double accel_std = std::sqrt(fit.sxx() / static_cast<double>(fit.count())) * r;
  if (accel_std < options_.min_accel_spread_mps2) {
    ++diagnostics_.flat_segments;
    return;
  }
  const double mass = (fit.slope() - vehicle_.wheel_inertia_kgm2) / (r * r);
  if (!(mass >= 0.5 * vehicle_.unladen_mass_kg && mass <= 2.0 * vehicle_.max_mass_kg)) {
    ++diagnostics_.implausible;
    return;
  }
  const double sin_grade = fit.intercept() / (mass * kGravity * r) - vehicle_.rolling_resistance_coeff;
  ++diagnostics_.fits;
  diagnostics_.last_mass_kg = mass;
  const double grade = std::asin(std::clamp(sin_grade, -1.0, 1.0));
  fits_.push_back(AccelFit{t_s, mass, grade, accel_std, fit.count()});
  masses_.push(mass);
  last_fit_s_ = t_s;
  estimate_.mass_kg.value = masses_.mean();
  estimate_.mass_kg.variance = masses_.variance();
  estimate_.mass_kg.valid = masses_.size() >= static_cast<std::size_t>(options_.min_events) &&
                            std::isfinite(estimate_.mass_kg.value);
  estimate_.grade_rad.value = grade;
  estimate_.grade_rad.valid = estimate_.mass_kg.valid;
}

namespace {

std::vector<ParameterSpec> accel_parameters() {
  const RitzenAccelOptions d;
  std::vector<ParameterSpec> p = WheelTorqueLine::Options::parameter_specs(d.line);
  p.push_back(ParameterSpec::number("gear_validity_s", d.gear_validity_s, 0.0, 60.0,
                                    "a gear's points count from this long after it engaged [s] (thesis 5.4)"));
  p.push_back(ParameterSpec::number("window_s", d.window_s, 0.1, 3600.0,
                                    "longest segment of points one line is fitted to [s]"));
  p.push_back(ParameterSpec::number("max_break_s", d.max_break_s, 0.01, 600.0,
                                    "a longer stretch without a usable point ends the segment [s]"));
  p.push_back(ParameterSpec::number("min_points_s", d.min_points_s, 0.01, 3600.0, "least time of points in a segment [s]"));
  p.push_back(ParameterSpec::number("min_accel_spread_mps2", d.min_accel_spread_mps2, 0.001, 10.0,
                                    "least standard deviation of a segment's accelerations [m/s^2]"));
  p.push_back(ParameterSpec::integer("window_events", d.window_events, 3, 1000,
                                     "fits in the trimmed-mean window (thesis ch. 6: 15)"));
  p.push_back(ParameterSpec::integer("min_events", d.min_events, 3, 1000,
                                     "fits before the mass is valid, at most window_events"));
  p.push_back(ParameterSpec::number("grade_hold_s", d.grade_hold_s, 0.0, 3600.0,
                                    "a fit's grade is valid this long after it [s]"));
  return p;
}

std::unique_ptr<Estimator> make_ritzen_accel(const EstimatorContext& c) {
  const EstimatorParameters& p = c.parameters;
  RitzenAccelOptions o;
  o.line = WheelTorqueLine::Options::from_parameters(p);
  o.gear_validity_s = p.number("gear_validity_s");
  o.window_s = p.number("window_s");
  o.max_break_s = p.number("max_break_s");
  o.min_points_s = p.number("min_points_s");
  o.min_accel_spread_mps2 = p.number("min_accel_spread_mps2");
  o.window_events = static_cast<int>(p.integer("window_events"));
  o.min_events = static_cast<int>(p.integer("min_events"));
  o.grade_hold_s = p.number("grade_hold_s");
  return std::make_unique<RitzenAccel>(c.name, c.vehicle, c.signals, o);
}

const EstimatorRegistration kRegistration{EstimatorInfo{
    "ritzen_accel",
    "mass and grade from a least-squares line through an acceleration's points, 15-fit trimmed mean (Ritzen 1998, 4.1)",
    {{bus_signal::kFrontAxleSpeed, bus_signal::kOutputShaftSpeed, bus_signal::kWheelSpeed},
     {bus_signal::kActualEngineTorque},
     {bus_signal::kCurrentGear}},
    accel_parameters(),
    make_ritzen_accel}};

}  // namespace

}  // namespace wb
