#pragma once
/// @file
/// Strict loaders of scenario and vehicle files (TOML). Every error is an InputError naming the file,
/// line, column and key, the value found and what is accepted; nothing is defaulted silently but
/// what docs/scenario_reference.md lists as a default.

#include <string>

#include "scenarios/scenario.hpp"
#include "scenarios/toml_reader.hpp"

namespace wb {

/// Reads a scenario file; relative paths in it are taken from the file's folder.
ScenarioSpec load_scenario(const std::string& path);
/// Reads a scenario from an already parsed root table (the loader of studies reuses this).
ScenarioSpec read_scenario(TomlTable& root);
/// Reads the `vehicle` table of a vehicle file or of a scenario that inlines its vehicle.
VehicleModel read_vehicle(TomlTable& vehicle);
/// Reads the vehicle file at `path` (its [vehicle] table); `referenced_from` names where the path
/// came from in messages (empty for a command-line argument).
VehicleModel load_vehicle(const std::string& path, const SourceLocation& referenced_from = {});
/// The [[estimator]] tables of the TOML file at `path` (a scenario file, or one that holds only
/// them; its other tables are not read), checked for `vehicle`.
std::vector<EstimatorSpec> load_estimators(const std::string& path, const VehicleModel& vehicle);
/// Fills what the driver believes of the vehicle (mass with its payload, resistances, gear ratios)
/// from the scenario's vehicle and payload; a study calls it again when it changes the payload.
void fill_driver_beliefs(ScenarioSpec& scenario);
/// Resolves `path` against the folder of `file` (absolute paths stay as they are).
std::string resolve_path(const std::string& file, const std::string& path);

}  // namespace wb
