#pragma once
/// @file
/// Writes a ScenarioSpec back as TOML with every default filled in and the vehicle inlined:
/// `scenario.resolved.toml`, which load_scenario() reads back to the same scenario.

#include <ostream>

#include "scenarios/scenario.hpp"

namespace wb {

/// Writes `scenario` as a self-contained scenario file (units at the edges as the loader reads them).
void write_resolved_scenario(std::ostream& out, const ScenarioSpec& scenario);

}  // namespace wb
