#pragma once
/// @file
/// The estimators weighbridge knows, their options (with units, ranges and defaults), and a factory.
/// Scenario loaders validate a user's options against this catalog before building anything.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "estimators/estimator.hpp"
#include "estimators/nominal_vehicle.hpp"

namespace wb {

/// One numeric option of an estimator.
struct EstimatorOption {
  std::string key;       ///< name in a scenario file, with its unit suffix (e.g. "min_speed_kmh")
  double default_value;  ///< value when the scenario does not give one
  double min;            ///< smallest accepted value (inclusive)
  double max;            ///< largest accepted value (inclusive)
  std::string doc;       ///< one line: what it does, with its unit
};

/// An estimator type: its name, what it is and its options.
struct EstimatorInfo {
  std::string type;                     ///< e.g. "rls_mff"
  std::string summary;                  ///< one line, with its source
  std::vector<EstimatorOption> options; ///< every option, with defaults
};

/// Options as key → value; keys absent take their defaults.
using EstimatorOptionValues = std::map<std::string, double>;

/// Every estimator type, in the order `weighbridge list estimators` prints them.
const std::vector<EstimatorInfo>& estimator_catalog();

/// The catalog entry of `type`, or nullptr if there is none.
const EstimatorInfo* find_estimator(const std::string& type);

/// Builds an estimator of `type` called `name` for `vehicle`, reading the bus that carries
/// `signals`. `options` must hold only keys of that type, within range (the loader has checked
/// them; InternalError otherwise); missing keys take defaults. Throws InputError for a combination
/// the ranges cannot express (e.g. p0 above its clamp) and for a bus without a signal it needs.
std::unique_ptr<Estimator> make_estimator(const std::string& type, const std::string& name,
                                          const EstimatorOptionValues& options, const NominalVehicle& vehicle,
                                          const SignalSet& signals);

}  // namespace wb
