#pragma once
/// @file
/// `weighbridge sweep`: a study with its files: runs.csv, summary.csv, study.json.

#include <string>

#include "montecarlo/study_tables.hpp"

namespace wb {

/// What a sweep leaves for the terminal.
struct SweepOutcome {
  std::vector<CellSummary> cells;       ///< the summary, for printing
  std::vector<std::string> factor_keys; ///< the other factors' keys (columns of CellSummary::levels)
  int failed_runs = 0;                  ///< runs that diverged
};

/// Runs `study` on `threads` threads and writes its tables into `directory`, which appears only
/// when they are all written (an interrupted sweep leaves nothing).
SweepOutcome sweep_to_directory(const StudySpec& study, int threads, const std::string& directory,
                                const StudyProgress& progress = {});

}  // namespace wb
