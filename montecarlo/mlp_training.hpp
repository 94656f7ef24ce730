#pragma once
/// @file
/// Training data and training for the `mlp` estimator ([RTME 2023] step 2): every run of a study is
/// driven with a telematics_zscore beside its estimators (the run one trip), and gives one row, the
/// trip's mean five inputs over its filtered 1 Hz rows (estimators/mlp_mass.hpp), labelled with the
/// run's true mass. The paper labels with its step-1 estimates; the harness knows the truth, so the
/// network learns the mass, not the step-1 error (the label leak of the extraction §6.2, item 9).
/// A run with fewer than the paper's 5 filtered rows gives no row ("the trip will be discarded").

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "estimators/mlp.hpp"
#include "estimators/mlp_trainers.hpp"
#include "montecarlo/study.hpp"

namespace wb {

/// One row per usable run.
struct MlpTrainingData {
  Eigen::MatrixXd inputs;            ///< one row per usable run, mlp_mass_input_names() columns
  Eigen::VectorXd mass_kg;           ///< the runs' true masses [kg]
  std::vector<std::size_t> runs;     ///< the study run index of each row
  std::size_t discarded = 0;         ///< runs with fewer than 5 filtered rows
  std::size_t failed = 0;            ///< runs that failed (diverged)
};

/// Drives every run of `study` on `threads` threads and collects its row (see file comment). The
/// study's scenario must be on a bus with GNSS (InputError otherwise, naming the signal).
MlpTrainingData collect_mlp_training_data(const StudySpec& study, int threads, const StudyProgress& progress = {});

/// A trained network and how it does on the rows it did not see.
struct MlpTrainingOutcome {
  Mlp mlp;                          ///< trained on ln(mass) of the training rows (ReLU, standardised, Adam)
  std::size_t train_rows = 0;       ///< rows trained on (80 %)
  std::size_t test_rows = 0;        ///< rows held out (20 %)
  double train_rmse_kg = 0.0;       ///< RMS mass error on the training rows [kg]
  double test_rmse_kg = 0.0;        ///< RMS mass error on the held-out rows [kg]
  double test_mean_abs_pct = 0.0;   ///< mean |error| of the held-out rows [% of the true mass]
  double test_within_10pct = 0.0;   ///< share of held-out rows within ±10 % ([RTME 2023] Table 9's measure) [0, 1]
};

/// Splits `data` 80/20 (rows shuffled by `training.seed`; at least one row held out), trains on the
/// 80 % and scores on the 20 %. InputError for fewer than 5 rows.
MlpTrainingOutcome train_mass_mlp(const MlpTrainingData& data, const MlpAdamOptions& training);

}  // namespace wb
