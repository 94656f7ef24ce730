#pragma once
/// @file
/// How a scenario asks for its plant: the fidelity (longitudinal or multibody), how much of the
/// driveline it simulates, and the integration settings.

namespace wb {

/// Which plant simulates the vehicle.
enum class Fidelity {
  kLongitudinal,  ///< the fast longitudinal plant (plant/longitudinal_plant.hpp): the Monte-Carlo workhorse
  kMultibody,     ///< the planar multibody reference plant in Simbody (plant/multibody_plant.hpp)
};

/// How much of the driveline the plant simulates.
enum class DrivelineModel {
  kRigid,  ///< rigid shafts, no torque lag, no tyre slip, a rigid trailer: the estimators' own model
  kFull,   ///< every part the vehicle file gives: compliance, lag, slip, the trailer's coupling
};

/// Integration settings of the plant.
struct PlantOptions {
  double max_step_s = 0.01;            ///< longest RK4 step [s], in (0, 0.01]; shorter where a mode needs it
  DrivelineModel model = DrivelineModel::kFull;  ///< which physics to simulate (longitudinal fidelity)
  bool track_energy = false;           ///< integrate the energy ledger (tests; costs a little)
  Fidelity fidelity = Fidelity::kLongitudinal;  ///< which plant
  /// Multibody: refresh Simbody's mass matrix and velocity terms at every RK4 stage instead of at the
  /// start of every step (the reference of the fast path, for tests).
  bool exact_inertia = false;
};

}  // namespace wb
