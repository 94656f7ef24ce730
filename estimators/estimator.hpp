#pragma once
/// @file
/// The one shape every estimator has. An estimator reads only the decoded bus (SignalSnapshot) and
/// the nominal vehicle it was built with; no estimator header knows a plant type (docs/conventions.md, Information boundary).

#include <cmath>
#include <string>

#include "core/signal_snapshot.hpp"

namespace wb {

/// One estimated quantity: its value, whether the estimator stands behind it, and its variance
/// where the estimator has one.
struct EstimatedQuantity {
  double value = std::nan("");     ///< SI value; NaN while the estimator has none
  double variance = std::nan("");  ///< variance of value [unit²]; NaN where the estimator does not estimate it
  bool valid = false;              ///< the estimator stands behind the value (converged, not reset)
};

/// What an estimator believes at one instant. A quantity the estimator does not estimate stays
/// NaN and not valid.
struct Estimate {
  EstimatedQuantity mass_kg;                   ///< total vehicle mass [kg]
  EstimatedQuantity grade_rad;                 ///< road grade, positive uphill [rad]
  EstimatedQuantity rolling_resistance_coeff;  ///< rolling-resistance coefficient C_r (tracks: f) [-]
};

/// An on-board estimator of mass, grade and rolling resistance (any of them) fed by the decoded bus.
class Estimator {
 public:
  virtual ~Estimator() = default;
  /// Called after each decoded frame, at the frame's time t_s, with the snapshot holding every frame
  /// up to it. Implementations look at SignalValue::count to tell new data from held data, and run
  /// at their own rate (resampling, or acting on the frames of one signal).
  virtual void update(double t_s, const SignalSnapshot& signals) = 0;
  /// The current estimate.
  virtual Estimate estimate() const = 0;
  /// The estimator's instance name, as written in estimates.csv and runs.csv.
  virtual const std::string& name() const = 0;
};

}  // namespace wb
