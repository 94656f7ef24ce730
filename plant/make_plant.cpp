#include "plant/make_plant.hpp"

#include "plant/longitudinal_plant.hpp"
#include "plant/multibody_plant.hpp"

namespace wb {

std::unique_ptr<Plant> make_plant(const VehicleParams& params, const Road& road, const PlantOptions& options) {
  if (options.fidelity == Fidelity::kMultibody) return std::make_unique<MultibodyPlant>(params, road, options);
  return std::make_unique<LongitudinalPlant>(params, road, options);
}

}  // namespace wb
