#include "estimators/mlp_mass.hpp"

#include <cmath>
#include <memory>
#include <utility>

#include "core/error.hpp"
#include "estimators/estimator_registry.hpp"

namespace wb {
namespace {

std::vector<ParameterSpec> mlp_parameters() {
  const TelematicsZscoreOptions d;
  using P = ParameterSpec;
  return {
      P::path("weights_file", "", "the MLP's weights (text, estimators/mlp.hpp; `weighbridge train` writes them); required"),
      P::integer("min_samples", d.min_samples, 1, 1000, "filtered samples of the trip before the mass is valid [-] ([RTME 2023] §2.2.5: 5)"),
      P::integer("max_samples", d.max_samples, 1, 100000, "samples averaged per trip, the first ones [-] (§2.2.5: 50)"),
      P::number("trip_break_s", d.trip_break_s, 0.0, 1.0e6, "a standstill this long ends the trip [s]; 0: the run is one trip"),
  };
}

std::unique_ptr<Estimator> make_mlp(const EstimatorContext& c) {
  const std::string& path = c.parameters.path("weights_file");
  require_input(!path.empty(), "mlp: weights_file is required (a weights file that `weighbridge train` writes)");
  Mlp mlp = Mlp::read_file(path);
  check_mlp_mass_weights(mlp, path);
  TelematicsZscoreOptions gates;
  gates.min_samples = static_cast<int>(c.parameters.integer("min_samples"));
  gates.max_samples = static_cast<int>(c.parameters.integer("max_samples"));
  gates.trip_break_s = c.parameters.number("trip_break_s");
  return std::make_unique<MlpMass>(c.name, c.vehicle, c.signals, gates, std::move(mlp));
}

const EstimatorRegistration kRegistration{EstimatorInfo{
    "mlp",
    "trip mass from an MLP (one hidden ReLU layer) of the trip's mean engine speed, wheel speed, % torque, "
    "vehicle GVW and GPS grade over the filtered 1 Hz rows ([RTME 2023] §2.4)",
    {{bus_signal::kWheelSpeed},
     {bus_signal::kEngineSpeed},
     {bus_signal::kActualEngineTorque},
     {bus_signal::kCurrentGear},
     {bus_signal::kGnssAltitude},
     {bus_signal::kGnssLatitude},
     {bus_signal::kGnssLongitude}},
    mlp_parameters(),
    make_mlp}};

}  // namespace

const std::vector<std::string>& mlp_mass_input_names() {
  static const std::vector<std::string> names = {"engine_speed_rpm", "wheel_speed_kmh", "torque_pct", "gvw_kg", "grade_pct"};
  return names;
}

Eigen::VectorXd mlp_mass_inputs(const TripFeatures& f) {
  Eigen::VectorXd x(5);
  x << f.engine_speed_rpm, f.wheel_speed_kmh, f.torque_pct, f.gvw_kg, f.grade_pct;
  return x;
}

void check_mlp_mass_weights(const Mlp& mlp, const std::string& file) {
  std::string expected;
  for (const std::string& s : mlp_mass_input_names()) expected += (expected.empty() ? "" : " ") + s;
  std::string found;
  for (const std::string& s : mlp.names().inputs) found += (found.empty() ? "" : " ") + s;
  if (found != expected) {
    throw InputError(SourceLocation{file, 0, 0, "inputs"}, "the mlp estimator needs the inputs '" + expected + "', found '" + found + "'");
  }
  if (mlp.names().target != kMlpMassTarget) {
    throw InputError(SourceLocation{file, 0, 0, "target"},
                     std::string("the mlp estimator needs the target '") + kMlpMassTarget + "', found '" + mlp.names().target + "'");
  }
}

MlpMass::MlpMass(std::string name, const NominalVehicle& vehicle, const SignalSet& signals,
                 const TelematicsZscoreOptions& gates, Mlp mlp)
    : name_(std::move(name)),
      samples_(name_ + ".samples", vehicle, signals, gates),
      mlp_(std::move(mlp)),
      min_samples_(gates.min_samples) {
  check_mlp_mass_weights(mlp_, "the weights");
}

void MlpMass::update(double t_s, const SignalSnapshot& signals) {
  samples_.update(t_s, signals);
  const TelematicsZscoreDiagnostics& d = samples_.diagnostics();
  if (d.trips != seen_trips_) {  // a trip break: hold the mass, not valid
    seen_trips_ = d.trips;
    seen_samples_ = 0;
    estimate_.mass_kg.valid = false;
  }
  const TripFeatures f = samples_.trip_features();
  if (f.samples == seen_samples_) return;
  seen_samples_ = f.samples;
  if (f.samples < static_cast<std::size_t>(min_samples_)) return;
  const double mass_kg = std::exp(mlp_.predict(mlp_mass_inputs(f)));
  if (!std::isfinite(mass_kg) || !(mass_kg > 0.0)) {
    estimate_.mass_kg.valid = false;
    return;
  }
  estimate_.mass_kg.value = mass_kg;
  estimate_.mass_kg.valid = true;
}

}  // namespace wb
