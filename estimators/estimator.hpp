#pragma once
/// @file
/// The one shape every estimator has. An estimator reads only the decoded bus (SignalSnapshot) and
/// the nominal vehicle it was built with; no estimator header knows a plant type (docs/conventions.md, Information boundary).

#include <cmath>
#include <string>

#include "core/signal_snapshot.hpp"

namespace wb {

/// What an estimator believes at one instant.
struct Estimate {
  double mass_kg = std::nan("");    ///< estimated total vehicle mass [kg]
  double grade_rad = std::nan("");  ///< estimated road grade, positive uphill [rad]; NaN if not estimated
  bool valid = false;               ///< the estimator stands behind these values (converged, not reset)
};

/// An on-board estimator of mass (and possibly grade) fed by the decoded bus.
class Estimator {
 public:
  virtual ~Estimator() = default;
  /// Called after each decoded frame, at the frame's time t_s, with the snapshot holding every frame
  /// up to it. Implementations look at SignalValue::count to tell new data from held data.
  virtual void update(double t_s, const SignalSnapshot& signals) = 0;
  /// The current estimate.
  virtual Estimate estimate() const = 0;
  /// The estimator's instance name, as written in estimates.csv and runs.csv.
  virtual const std::string& name() const = 0;
};

}  // namespace wb
