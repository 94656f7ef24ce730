#include "estimators/estimator_registry.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"

namespace wb {
namespace {

// The registry, built on first use: registrations run during static initialisation, in an order
// no one controls, so it cannot be a namespace-scope object of its own.
struct Registry {
  std::vector<EstimatorInfo> types;  // ordered by type
  std::string duplicate;             // a type registered twice, reported when the registry is read
};

Registry& registry() {
  static Registry r;
  return r;
}

std::string signal_text(SignalName s) { return std::string(s.name) + " [" + std::string(s.unit) + "]"; }

}  // namespace

EstimatorRegistration::EstimatorRegistration(EstimatorInfo info) {
  Registry& r = registry();
  const auto at = std::lower_bound(r.types.begin(), r.types.end(), info.type,
                                   [](const EstimatorInfo& a, const std::string& type) { return a.type < type; });
  if (at != r.types.end() && at->type == info.type) {
    r.duplicate = info.type;
    return;
  }
  r.types.insert(at, std::move(info));
}

const std::vector<EstimatorInfo>& estimator_catalog() {
  const Registry& r = registry();
  WB_CHECK(r.duplicate.empty(), "estimator type '" + r.duplicate + "' is registered twice");
  return r.types;
}

const EstimatorInfo* find_estimator(const std::string& type) {
  for (const EstimatorInfo& info : estimator_catalog()) {
    if (info.type == type) return &info;
  }
  return nullptr;
}

const ParameterSpec* find_parameter(const EstimatorInfo& info, const std::string& key) {
  for (const ParameterSpec& p : info.parameters) {
    if (p.key == key) return &p;
  }
  return nullptr;
}

std::string missing_signal(const EstimatorInfo& info, const SignalSet& signals) {
  for (const std::vector<SignalName>& alternatives : info.needs) {
    const bool carried = std::any_of(alternatives.begin(), alternatives.end(),
                                     [&](SignalName s) { return signals.find(s) != SignalSet::kAbsent; });
    if (carried) continue;
    std::string names;
    for (const SignalName s : alternatives) names += (names.empty() ? "" : " or ") + signal_text(s);
    return info.type + " needs the signal " + names + ", which this bus does not carry";
  }
  return "";
}

std::unique_ptr<Estimator> make_estimator(const std::string& type, const std::string& name,
                                          const EstimatorParameters& parameters, const NominalVehicle& vehicle,
                                          const SignalSet& signals) {
  const EstimatorInfo* info = find_estimator(type);
  WB_CHECK(info != nullptr, "unknown estimator type '" + type + "'");
  EstimatorParameters all = EstimatorParameters::defaults(info->parameters);
  for (const auto& [key, value] : parameters.values()) {
    const ParameterSpec* spec = find_parameter(*info, key);
    WB_CHECK(spec != nullptr, "estimator '" + type + "' has no parameter '" + key + "'");
    const std::string why = spec->check(value);
    WB_CHECK(why.empty(), "estimator '" + type + "': " + why);
    all.set(key, value);
  }
  const std::string missing = missing_signal(*info, signals);
  require_input(missing.empty(), missing);
  std::unique_ptr<Estimator> estimator = info->make(EstimatorContext{name, all, vehicle, signals});
  WB_CHECK(estimator != nullptr, "the factory of estimator '" + type + "' built nothing");
  return estimator;
}

}  // namespace wb
