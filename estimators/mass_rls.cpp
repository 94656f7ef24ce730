#include "estimators/mass_rls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "estimators/estimator_registry.hpp"
#include "estimators/kinematic_mass_parameters.hpp"

namespace wb {
namespace {

void check(bool ok, const char* key, double value, const char* range) {
  require_input(ok, std::string("rls, rls_ff: ") + key + " = " + std::to_string(value) + " is outside " + range);
}

}  // namespace

void MassRlsOptions::validate() const {
  check(std::isfinite(lambda) && lambda > 0.0 && lambda <= 1.0, "lambda", lambda, "(0, 1]");
  check(std::isfinite(initial_mass_kg) && initial_mass_kg > 0.0, "initial_mass_kg", initial_mass_kg, "(0, inf)");
  check(std::isfinite(p0) && p0 > 0.0, "p0", p0, "(0, inf)");
  check(std::isfinite(p_min) && p_min >= 0.0 && p_min <= p0, "p_min", p_min, "[0, p0]");
  check(std::isfinite(p_max) && (p_max == 0.0 || p_max >= p_min), "p_max", p_max, "0 (none) or [p_min, inf)");
  regression.validate();
}

MassRls::Rls::Options MassRls::rls_options(const NominalVehicle& vehicle, const MassRlsOptions& o) {
  o.validate();
  vehicle.validate();
  const double c2 = KinematicGradeRegression::torque_form_scale(vehicle);
  Rls::Options r;
  r.lambda(0) = o.lambda;
  r.p0(0) = (o.p_max > 0.0 ? std::min(o.p0, o.p_max) : o.p0) * c2;  // a bound below P(0) starts P at it
  r.p_min(0) = o.p_min * c2;
  r.p_max(0) = o.p_max > 0.0 ? o.p_max * c2 : std::numeric_limits<double>::infinity();
  r.validate();
  return r;
}

MassRls::MassRls(std::string name, const NominalVehicle& vehicle, const SignalSet& signals, const MassRlsOptions& options)
    : name_(std::move(name)),
      options_(options),
      band_min_kg_(0.5 * vehicle.unladen_mass_kg),
      band_max_kg_(2.0 * vehicle.max_mass_kg),
      regression_(vehicle, signals, options.regression),
      rls_(rls_options(vehicle, options), Rls::Vector::Constant(options.initial_mass_kg)) {
  diagnostics_.p = rls_.p()(0, 0);
  refresh_mass();
}

void MassRls::update(double t_s, const SignalSnapshot& signals) {
  if (regression_.update(t_s, signals)) {
    ++diagnostics_.samples;
    const KinematicSample& s = regression_.sample();
    estimate_.grade_rad.value = s.grade_rad;
    if (s.accept) {
      const Rls::Vector before = rls_.theta();
      const Rls::UpdateResult result = rls_.update(Rls::Vector::Constant(s.regressor_mps2), s.output_n);
      if (!std::isnan(result.error)) {  // NaN: rejected (cannot happen: the model feeds finite values)
        ++diagnostics_.accepted_updates;
        if (!rls_.theta().allFinite()) {  // a step past the double range (absurd data): restart from before it
          rls_.reset(before);
          ++diagnostics_.overflows;
        }
        if (result.p_clamped != 0) ++diagnostics_.p_clamps;
        if (result.p_lost) ++diagnostics_.p_losses;
        diagnostics_.last_update_t_s = s.t_s;
        diagnostics_.regressor_mps2 = s.regressor_mps2;
        diagnostics_.output_n = s.output_n;
        diagnostics_.error_n = result.error;
        diagnostics_.p = rls_.p()(0, 0);
        refresh_mass();
      }
    }
  }
  estimate_.grade_rad.valid = regression_.fresh(t_s);
}

void MassRls::refresh_mass() {
  const double m = rls_.theta()(0);
  estimate_.mass_kg.value = m;
  estimate_.mass_kg.valid = std::isfinite(m) && m >= band_min_kg_ && m <= band_max_kg_ &&
                            diagnostics_.accepted_updates >= options_.min_updates;
}

namespace {

std::unique_ptr<Estimator> make(const EstimatorContext& c) {
  const EstimatorParameters& p = c.parameters;
  MassRlsOptions o;
  o.lambda = p.number("lambda");
  o.initial_mass_kg = p.number("initial_mass_kg");
  o.p0 = p.number("p0_s4_per_m4");
  o.p_min = p.number("p_min_s4_per_m4");
  o.p_max = p.number("p_max_s4_per_m4");
  o.min_updates = static_cast<std::uint32_t>(p.integer("min_updates"));
  o.regression = kinematic_regression_options(p);
  return std::make_unique<MassRls>(c.name, c.vehicle, c.signals, o);
}

std::vector<ParameterSpec> parameters(double lambda) {
  std::vector<ParameterSpec> specs = {
      ParameterSpec::number("lambda", lambda, 0.9, 1.0,
                            "forgetting factor per update [-] (1: none; [Shuttle 2024] §3.4: 0.995)"),
      ParameterSpec::number("initial_mass_kg", 2000.0, 1.0, 1.0e6, "start mass m̂(0) [kg] ([Shuttle 2024] §4: 2000)"),
      ParameterSpec::number("p0_s4_per_m4", 1000.0, 1.0e-6, 1.0e12,
                            "P(0) in the thesis's torque form [s⁴/m⁴] (eq. 3.11: 1000), × (r_w/(G·η))² inside"),
      ParameterSpec::number("p_min_s4_per_m4", 0.0, 0.0, 1.0e12, "lower bound of P, torque form [s⁴/m⁴]; 0: none (at most p0)"),
      ParameterSpec::number("p_max_s4_per_m4", 0.0, 0.0, 1.0e12,
                            "upper bound of P against wind-up, torque form [s⁴/m⁴]; 0: none, as the thesis (below p0: P starts at it)"),
      ParameterSpec::integer("min_updates", 50, 0, 1000000, "accepted updates before the mass is valid [-]"),
  };
  for (ParameterSpec& s : kinematic_regression_parameters()) specs.push_back(std::move(s));
  return specs;
}

std::vector<std::vector<SignalName>> needs() { return kinematic_regression_needs(); }

// One code path, two types: rls and rls_ff differ only in the default of lambda.
const EstimatorRegistration kRls{EstimatorInfo{
    "rls", "mass by recursive least squares without forgetting on the kinematic grade ([Shuttle 2024] eq. 3.9-3.11)",
    needs(), parameters(1.0), make}};
const EstimatorRegistration kRlsFf{EstimatorInfo{
    "rls_ff", "mass by recursive least squares with one forgetting factor, 0.995, on the kinematic grade ([Shuttle 2024] eq. 3.12-3.13)",
    needs(), parameters(0.995), make}};

}  // namespace
}  // namespace wb
