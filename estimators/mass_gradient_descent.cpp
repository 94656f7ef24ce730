#include "estimators/mass_gradient_descent.hpp"

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "estimators/estimator_registry.hpp"
#include "estimators/kinematic_mass_parameters.hpp"

namespace wb {
namespace {

void check(bool ok, const char* key, double value, const char* range) {
  require_input(ok, std::string("gd: ") + key + " = " + std::to_string(value) + " is outside " + range);
}

double validated_gain(const NominalVehicle& vehicle, const MassGradientDescentOptions& o) {
  o.validate();
  vehicle.validate();
  return o.gain * KinematicGradeRegression::torque_form_scale(vehicle);
}

}  // namespace

void MassGradientDescentOptions::validate() const {
  check(std::isfinite(gain) && gain >= 0.0, "gain", gain, "[0, inf)");
  check(std::isfinite(initial_mass_kg) && initial_mass_kg > 0.0, "initial_mass_kg", initial_mass_kg, "(0, inf)");
  regression.validate();
}

MassGradientDescent::MassGradientDescent(std::string name, const NominalVehicle& vehicle, const SignalSet& signals,
                                         const MassGradientDescentOptions& options)
    : name_(std::move(name)),
      options_(options),
      force_gain_(validated_gain(vehicle, options)),
      band_min_kg_(0.5 * vehicle.unladen_mass_kg),
      band_max_kg_(2.0 * vehicle.max_mass_kg),
      regression_(vehicle, signals, options.regression),
      mass_kg_(options.initial_mass_kg) {
  refresh_mass();
}

void MassGradientDescent::update(double t_s, const SignalSnapshot& signals) {
  if (regression_.update(t_s, signals)) {
    ++diagnostics_.samples;
    const KinematicSample& s = regression_.sample();
    estimate_.grade_rad.value = s.grade_rad;
    if (s.accept) {
      const double error = s.output_n - s.regressor_mps2 * mass_kg_;
      const double next = mass_kg_ + options_.regression.accel_period_s * force_gain_ * s.regressor_mps2 * error;
      ++diagnostics_.accepted_updates;
      if (std::isfinite(next)) {
        mass_kg_ = next;
      } else {
        ++diagnostics_.overflows;  // the plain law beyond its stability bound: hold, say so
      }
      diagnostics_.last_update_t_s = s.t_s;
      diagnostics_.regressor_mps2 = s.regressor_mps2;
      diagnostics_.output_n = s.output_n;
      diagnostics_.error_n = error;
      refresh_mass();
    }
  }
  estimate_.grade_rad.valid = regression_.fresh(t_s);
}

void MassGradientDescent::refresh_mass() {
  estimate_.mass_kg.value = mass_kg_;
  estimate_.mass_kg.valid = mass_kg_ >= band_min_kg_ && mass_kg_ <= band_max_kg_ &&
                            diagnostics_.accepted_updates >= options_.min_updates;
}

namespace {

std::unique_ptr<Estimator> make(const EstimatorContext& c) {
  const EstimatorParameters& p = c.parameters;
  MassGradientDescentOptions o;
  o.gain = p.number("gain_s3_per_m4");
  o.initial_mass_kg = p.number("initial_mass_kg");
  o.min_updates = static_cast<std::uint32_t>(p.integer("min_updates"));
  o.regression = kinematic_regression_options(p);
  return std::make_unique<MassGradientDescent>(c.name, c.vehicle, c.signals, o);
}

std::vector<ParameterSpec> parameters() {
  std::vector<ParameterSpec> specs = {
      ParameterSpec::number("gain_s3_per_m4", 1000.0, 0.0, 1.0e6,
                            "p_0 of eq. 3.8 in the thesis's torque form [s³/m⁴] (not given there; 1000 derived), × (r_w/(G·η))² inside"),
      ParameterSpec::number("initial_mass_kg", 2000.0, 1.0, 1.0e6, "start mass m̂(0) [kg] ([Shuttle 2024] §4: 2000)"),
      ParameterSpec::integer("min_updates", 50, 0, 1000000, "accepted updates before the mass is valid [-]"),
  };
  for (ParameterSpec& s : kinematic_regression_parameters()) specs.push_back(std::move(s));
  return specs;
}

const EstimatorRegistration kRegistration{EstimatorInfo{
    "gd", "mass by gradient descent on the torque error on the kinematic grade ([Shuttle 2024] eq. 3.8)",
    kinematic_regression_needs(), parameters(), make}};

}  // namespace
}  // namespace wb
