#pragma once
/// @file
/// The plant a scenario asks for, behind the Plant interface.

#include <memory>

#include "plant/plant.hpp"
#include "plant/plant_options.hpp"
#include "plant/vehicle_params.hpp"
#include "road_profiles/road.hpp"

namespace wb {

/// The plant of a vehicle on a road at the fidelity `options` asks for. `road` must outlive it.
/// Throws InputError if the vehicle lacks what the fidelity needs (the multibody geometry).
std::unique_ptr<Plant> make_plant(const VehicleParams& params, const Road& road, const PlantOptions& options);

}  // namespace wb
