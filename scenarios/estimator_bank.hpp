#pragma once
/// @file
/// The estimators' side of a run, the same in the closed loop and in a replay of a log: frames in
/// through the decoder, every estimator updated after each frame at the frame's time, and at the end
/// of each tick every estimate scored against the truth and traced. What the two paths share is
/// one code path, so a log the simulator wrote, replayed, gives the estimates of its run.

#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "can/can_decoder.hpp"
#include "core/truth_sample.hpp"
#include "estimators/estimator.hpp"
#include "estimators/nominal_vehicle.hpp"
#include "scenarios/run_metrics.hpp"
#include "scenarios/scenario.hpp"

namespace wb {

/// Called after each update of estimator `index` (scenario order), with the snapshot it read.
using EstimatorObserver = std::function<void(std::size_t index, const Estimator& estimator, const SignalSnapshot& signals)>;

/// The estimators of a run and their metrics.
class EstimatorBank {
 public:
  /// The estimators `specs` for `nominal`, reading the signals of `catalog` (which must outlive the
  /// bank) decoded with `decoder`; scored by `metrics`.
  EstimatorBank(const MessageCatalog& catalog, const DecoderOptions& decoder, const std::vector<EstimatorSpec>& specs,
                const NominalVehicle& nominal, const MetricsOptions& metrics);

  /// Decodes a frame and updates every estimator at its time; `observer` (may be empty) sees each update.
  void on_frame(const CanFrame& frame, const EstimatorObserver& observer = {});
  /// The end of a tick at t_end: each estimate is scored against `truth` and, when `estimates_csv`
  /// is given, written as an estimates.csv row.
  void on_tick(double t_end, const TruthSample& truth, std::ostream* estimates_csv);

  /// Each estimator's metrics so far, in scenario order.
  std::vector<EstimatorMetrics> metrics() const;
  /// The estimators' names, in scenario order.
  const std::vector<std::string>& names() const { return names_; }
  /// The decoder, for its counts.
  const CanDecoder& decoder() const { return decoder_; }

 private:
  CanDecoder decoder_;
  SignalSnapshot snapshot_;
  std::vector<std::unique_ptr<Estimator>> estimators_;
  std::vector<MetricsAccumulator> accumulators_;
  std::vector<std::string> names_;
};

/// The header line of estimates.csv (docs/outputs.md lists the columns).
std::string estimates_csv_header();

}  // namespace wb
