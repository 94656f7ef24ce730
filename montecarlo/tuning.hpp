#pragma once
/// @file
/// `weighbridge tune`: an estimator's parameters searched for the best value of a metric over a
/// study's runs. The plant runs once per run; every trial scores the estimator, with its trial
/// parameters, on the recorded frames and truth (scenarios/run_recording.hpp), which gives what
/// re-simulating would, bit for bit.
///
/// The objective is a statistic (mean, P50 or P95, nearest rank) over the runs of the metric's
/// badness (run_metrics.hpp: |e| for a signed error, the value for an RMS or a time, 1 − x for a
/// share, |ln x| for a NEES); a run where the metric is NaN counts kMissingPenalty. Whole-number
/// parameters are scored, and recorded, rounded. The search is
/// NLopt's: DIRECT-L over the box for 70 % of the trials, then Subplex from its best for the rest.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "montecarlo/study.hpp"

namespace wb {

/// Badness of a run whose metric is NaN (never valid, not within ±5 % at the end...): worse than any
/// value a metric takes, so the search is never rewarded for switching the estimator off.
inline constexpr double kMissingPenalty = 1e9;

/// One parameter searched, within [low, high].
struct TuningParameter {
  std::string key;    ///< a number (or whole number) parameter of the estimator's type
  double low = 0.0;   ///< lower bound
  double high = 0.0;  ///< upper bound, above low
};

/// What `tune` searches and for what.
struct TuningOptions {
  std::string estimator;                    ///< the base scenario's [[estimator]] name
  std::vector<TuningParameter> parameters;  ///< the box searched
  std::string metric;                       ///< a metric_fields() name
  std::string statistic = "p95";            ///< mean, p50 or p95 over the runs
  int trials = 200;                         ///< objective evaluations, the default's excepted
  int threads = 1;                          ///< runs scored in parallel
};

/// One evaluation of the objective.
struct TuningTrial {
  std::vector<double> values;  ///< the parameters' values, in TuningOptions order
  double objective = 0.0;      ///< the statistic of the badness over the runs
};

/// What a tuning run found.
struct TuningResult {
  std::vector<TuningTrial> trials;  ///< every trial, in order
  std::size_t best = 0;             ///< index of the lowest objective
  double default_objective = 0.0;   ///< the objective at the scenario's own parameter values
  std::vector<double> default_values;  ///< those values
  std::size_t runs = 0;             ///< runs of the study scored per trial
  double simulate_s = 0.0;          ///< wall time to simulate the runs once [s]
  double trials_s = 0.0;            ///< wall time of all the trials [s]
};

/// Checks `options` against the study (the estimator exists, each key is a number parameter of its
/// type and the box lies within its range, the metric and statistic exist); InputError otherwise.
void check_tuning(const StudySpec& study, const TuningOptions& options);

/// The point of [low, high] (per dimension) where `objective` is lowest, found by DIRECT-L for 70 %
/// of `evaluations` and Subplex from its best for the rest (both NLopt). Deterministic.
std::vector<double> minimize_in_box(const std::function<double(const std::vector<double>&)>& objective,
                                    const std::vector<double>& low, const std::vector<double>& high, int evaluations);

/// Tunes (see the file comment); `progress` is told the trials done. A stop request
/// (core/interrupt.hpp) throws Interrupted between trials.
TuningResult tune(const StudySpec& study, const TuningOptions& options, const std::function<void(int done)>& progress = {});

}  // namespace wb
