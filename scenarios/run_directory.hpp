#pragma once
/// @file
/// `weighbridge run`: one closed-loop run with all its files (docs/outputs.md lists the columns):
/// scenario.resolved.toml, truth.csv, estimates.csv, bus.log (candump -L), bus.dbc, metrics.json.

#include <string>
#include <vector>

#include "scenarios/closed_loop_runner.hpp"

namespace wb {

/// The files a run directory holds (and the only ones an earlier run directory may hold to be replaced).
const std::vector<std::string>& run_output_files();

/// Runs `scenario` and writes its files into `directory`, which appears only when all are written
/// (an interrupted run leaves nothing); `progress` is told the simulated time as the run goes.
RunResult run_to_directory(const ScenarioSpec& scenario, const std::string& directory, const RunProgress& progress = {});

}  // namespace wb
