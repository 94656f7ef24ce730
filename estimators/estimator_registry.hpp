#pragma once
/// @file
/// The registry of estimator types. Each estimator registers itself, in its own source file, with
/// an EstimatorRegistration: its type name, what it is, the signals it reads, its parameters and a
/// factory. An estimator written outside the project registers the same way (examples/
/// custom_estimator). Scenario loaders check a user's parameters against the registry before
/// building anything.
///
///   namespace {
///   const wb::EstimatorRegistration kRegistration{{
///       "my_estimator", "one line, with its source",
///       {{wb::bus_signal::kWheelSpeed}, {wb::bus_signal::kActualEngineTorque, wb::bus_signal::kMotorTorque}},
///       {wb::ParameterSpec::number("lambda", 0.995, 0.9, 1.0, "forgetting factor [-]")},
///       [](const wb::EstimatorContext& c) { return std::make_unique<MyEstimator>(c); }}};
///   }

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/signal_snapshot.hpp"
#include "estimators/estimator.hpp"
#include "estimators/estimator_parameters.hpp"
#include "estimators/nominal_vehicle.hpp"

namespace wb {

/// What a factory builds an estimator from. Every reference outlives the call only; the estimator
/// copies what it keeps.
struct EstimatorContext {
  const std::string& name;                ///< instance name, as in estimates.csv
  const EstimatorParameters& parameters;  ///< every parameter of its type, checked against its spec
  const NominalVehicle& vehicle;          ///< the nominal vehicle (never the truth)
  const SignalSet& signals;               ///< the signals the bus carries; find() gives their indices
};

/// Builds an estimator; throws InputError for a combination of parameters the per-key ranges
/// cannot express, or a vehicle the method does not apply to.
using EstimatorFactory = std::function<std::unique_ptr<Estimator>(const EstimatorContext&)>;

/// An estimator type.
struct EstimatorInfo {
  std::string type;     ///< e.g. "rls_mff"
  std::string summary;  ///< one line, with its source
  /// The signals it needs: each entry a list of alternatives, one of which the bus must carry
  /// (e.g. {actual_engine_torque, motor_torque}). Signals it reads only when present are not listed.
  std::vector<std::vector<SignalName>> needs;
  std::vector<ParameterSpec> parameters;  ///< every parameter, with defaults
  EstimatorFactory make;                  ///< the factory
};

/// Registers an estimator type when constructed (a namespace-scope object in the estimator's own
/// source). A type registered twice is an InternalError when the registry is first read.
class EstimatorRegistration {
 public:
  explicit EstimatorRegistration(EstimatorInfo info);
};

/// Every estimator type, ordered by type name (as `weighbridge list estimators` prints them).
const std::vector<EstimatorInfo>& estimator_catalog();

/// The registry entry of `type`, or nullptr if there is none.
const EstimatorInfo* find_estimator(const std::string& type);

/// The parameter `key` of an estimator type, or nullptr.
const ParameterSpec* find_parameter(const EstimatorInfo& info, const std::string& key);

/// The first of `info.needs` the bus that carries `signals` cannot meet, as a message; "" if it
/// meets them all.
std::string missing_signal(const EstimatorInfo& info, const SignalSet& signals);

/// Builds an estimator of `type` called `name` for `vehicle`, reading the bus that carries
/// `signals`. Every value of `parameters` must fit its spec, and keys absent take their defaults
/// (InternalError for an unknown type or key, or a value outside its spec: loaders check first).
/// Throws InputError for a bus without a signal it needs, and whatever the factory throws.
std::unique_ptr<Estimator> make_estimator(const std::string& type, const std::string& name,
                                          const EstimatorParameters& parameters, const NominalVehicle& vehicle,
                                          const SignalSet& signals);

}  // namespace wb
