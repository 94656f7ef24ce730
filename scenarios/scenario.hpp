#pragma once
/// @file
/// A scenario, validated and with every default filled in: the vehicle (nominal, and how the truth
/// departs from it), the road, the driver and drive cycle, sensors and bus, estimators, metrics.
/// Loaded from TOML by scenario_loader.hpp; written back by scenario_writer.hpp.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "can/j1939_bus.hpp"
#include "can/sensors.hpp"
#include "drivers/speed_profile_driver.hpp"
#include "estimators/estimator_registry.hpp"
#include "plant/vehicle_params.hpp"

namespace wb {

/// A vehicle file: the catalog (nominal) vehicle.
struct VehicleModel {
  std::string name;                    ///< e.g. "truck_4x2_19t"
  std::string description;             ///< one line
  double unladen_mass_kg = 0.0;        ///< kerb mass [kg]
  double max_mass_kg = 0.0;            ///< GVW rating [kg]
  BodyParams body;                     ///< nominal body; body.mass_kg is the unladen mass
  DrivelineParams driveline;           ///< nominal driveline
  double upshift_speed_radps = 0.0;    ///< the driver's default upshift engine speed [rad/s]
  double downshift_speed_radps = 0.0;  ///< the driver's default downshift engine speed [rad/s]
};

/// How the true vehicle of a run departs from the nominal one (docs/models.md, Truth and nominal).
struct TruthDeviation {
  double payload_kg = 0.0;                  ///< load on top of the unladen mass [kg]
  double rolling_resistance_scale = 1.0;    ///< true C_r / nominal C_r
  double drag_area_scale = 1.0;             ///< true C_dA / nominal C_dA
  double driveline_efficiency_scale = 1.0;  ///< true / nominal efficiency of the final drive
  double accessory_torque_nm = 0.0;         ///< accessory torque the calibration does not know [N·m]
};

/// One estimator instance of a scenario.
struct EstimatorSpec {
  std::string type;               ///< catalog type, e.g. "rls_mff"
  std::string name;               ///< instance name in outputs (default: the type)
  EstimatorOptionValues options;  ///< every option of the type, defaults filled in
};

/// What the metrics score.
struct MetricsOptions {
  double score_after_s = 0.0;  ///< the scored window starts here [s] and runs to the end
};

/// A complete, validated scenario.
struct ScenarioSpec {
  std::string name;                   ///< scenario name
  std::string source_file;            ///< the file it was read from (for messages)
  double tick_s = 0.01;               ///< communication tick [s]
  double duration_s = 0.0;            ///< simulated time [s]
  std::uint64_t seed = 1;             ///< run seed: every random stream derives from it
  VehicleModel vehicle;               ///< nominal vehicle
  TruthDeviation truth;               ///< the true vehicle relative to the nominal
  std::vector<double> road_distance_m;  ///< grade breakpoints [m] (one point: constant grade)
  std::vector<double> road_grade_rad;   ///< grade at the breakpoints [rad], positive uphill
  std::string cycle_path;             ///< drive cycle CSV, as resolved (absolute or relative to the cwd)
  std::shared_ptr<const DriveCycle> cycle;  ///< the cycle, read once and shared by every run of a study
  SpeedProfileDriverParams driver;    ///< driver habits; mass and beliefs are filled from the vehicle
  SensorOptions sensors;              ///< sensor noise
  BusOptions bus;                     ///< message timing
  std::vector<EstimatorSpec> estimators;  ///< estimators under test
  MetricsOptions metrics;             ///< scoring
  double trace_period_s = 0.1;        ///< period of truth.csv and estimates.csv rows [s]
};

/// Largest payload a scenario may load: twice the rated payload (overload studies), and a total
/// mass within what the plant accepts (BodyParams: 2e5 kg).
double max_payload_kg(const VehicleModel& vehicle);
/// The true vehicle of a scenario: the nominal one with its payload and deviations applied.
VehicleParams true_vehicle(const ScenarioSpec& scenario);
/// What the calibration engineer believes: the nominal vehicle, for estimators.
NominalVehicle nominal_vehicle(const VehicleModel& vehicle);

}  // namespace wb
