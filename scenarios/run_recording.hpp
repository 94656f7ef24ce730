#pragma once
/// @file
/// A run kept for scoring again: every frame the estimators were given, in order, and at the end
/// of each tick the truth they were scored against. Scoring other estimators (or the same with
/// other parameters, as a tuner does) on a recording gives, bit for bit, what the closed loop would
/// give them, without simulating the plant again.

#include <cstddef>
#include <vector>

#include "can/can_frame.hpp"
#include "can/message_catalog.hpp"
#include "estimators/nominal_vehicle.hpp"
#include "scenarios/run_metrics.hpp"
#include "scenarios/scenario.hpp"

namespace wb {

/// What a run's estimators saw and were scored against.
struct RunRecording {
  /// The end of a tick: the frames given so far, and the truth the metrics read.
  struct Tick {
    double t_s = 0.0;                       ///< the truth's time [s]
    std::size_t frames_end = 0;             ///< frames [0, frames_end) were given before it
    double mass_kg = 0.0;                   ///< true mass [kg]
    double grade_rad = 0.0;                 ///< true grade [rad]
    double rolling_resistance_coeff = 0.0;  ///< the truth's effective C_r [-]
  };
  std::vector<CanFrame> frames;  ///< every frame the estimators were given, in order
  std::vector<Tick> ticks;       ///< every tick, in order
  DrivingSummary driving;        ///< how the vehicle drove (the metrics' NaN reasons read it)
  bool ok = true;                ///< the run did not fail
};

/// Scores `specs` for `nominal` on `recording`, reading the signals of `catalog`, as the closed
/// loop scores them: the same frames at the same times, the same truth at the same ticks.
std::vector<EstimatorMetrics> score_recording(const RunRecording& recording, const MessageCatalog& catalog,
                                              const std::vector<EstimatorSpec>& specs, const NominalVehicle& nominal,
                                              const MetricsOptions& metrics);

}  // namespace wb
