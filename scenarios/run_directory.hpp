#pragma once
/// @file
/// `weighbridge run`: one closed-loop run with all its files (docs/outputs.md lists the columns):
/// scenario.resolved.toml, truth.csv, estimates.csv, bus.log (candump -L), bus.dbc, metrics.json.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "scenarios/closed_loop_runner.hpp"

namespace wb {

/// A number for JSON: NaN (and infinities) as null, which MATLAB, pandas and numpy read as NaN.
nlohmann::json number_or_null(double v);
/// Each estimator's metrics as metrics.json holds them, by name (NaN as null, with its reasons).
nlohmann::json estimators_json(const std::vector<std::string>& names, const std::vector<EstimatorMetrics>& metrics);

/// The files a run directory holds (and the only ones an earlier run directory may hold to be replaced).
const std::vector<std::string>& run_output_files();

/// Runs `scenario` and writes its files into `directory`, which appears only when all are written
/// (an interrupted run leaves nothing); `progress` is told the simulated time as the run goes.
RunResult run_to_directory(const ScenarioSpec& scenario, const std::string& directory, const RunProgress& progress = {});

}  // namespace wb
