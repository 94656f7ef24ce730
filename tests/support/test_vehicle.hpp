#pragma once
/// @file
/// A truck-like vehicle for unit tests, built in code so plant tests do not depend on the loaders.
/// The numbers are those of scenarios/library/vehicles/truck_4x2_19t.toml at rated payload, rigid
/// (no shafts' compliance, torque lag, tyre model or accessory profile);
/// tests/scenarios/scenario_test.cpp holds the two together.

#include "core/units.hpp"
#include "scenarios/scenario.hpp"
#include "plant/vehicle_params.hpp"

namespace wb::test {

/// The engine of the 4x2 truck: 700 N·m flat from 1200 to 2000 rpm.
inline DieselEngineParams truck_engine() {
  DieselEngineParams e;
  for (double rpm : {600.0, 800.0, 1000.0, 1200.0, 2000.0, 2200.0, 2400.0, 2600.0}) {
    e.speed_radps.push_back(rpm * kRpmToRadPerS);
  }
  e.full_load_torque_nm = {350.0, 450.0, 600.0, 700.0, 700.0, 645.0, 593.0, 0.0};
  e.friction_torque_nm = {49.0, 51.0, 53.0, 55.0, 67.0, 70.0, 73.0, 77.0};
  e.idle_speed_radps = 600.0 * kRpmToRadPerS;
  e.inertia_kgm2 = 1.35;
  e.reference_torque_nm = 700.0;
  return e;
}

/// A 4x2 truck of 18.5 t with a 6-speed box and a flat-topped engine map.
inline VehicleParams truck_params() {
  VehicleParams p;
  p.body.mass_kg = 18500.0;
  p.body.drag_area_m2 = 5.25;
  p.body.air_density_kgpm3 = 1.2;
  p.body.max_brake_force_n = 120000.0;
  WheelsParams wheels;
  wheels.radius_m = 0.5;
  wheels.inertia_kgm2 = 75.0;
  wheels.rolling_resistance_coeff = 0.0065;
  p.running_gear = wheels;
  p.driveline.prime_mover = truck_engine();
  p.driveline.clutch = ClutchParams{1000.0 * kRpmToRadPerS, true};
  GearboxParams& g = p.driveline.gearbox;
  g.kind = GearboxKind::kManual;
  g.ratios = {6.75, 3.60, 2.13, 1.39, 1.00, 0.78};
  g.efficiencies = {0.96, 0.96, 0.96, 0.96, 0.98, 0.965};
  g.inertia_kgm2 = 0.15;
  g.shift_time_s = 1.0;
  p.driveline.final_drive_ratio = 5.43;
  p.driveline.final_drive_efficiency = 0.95;
  return p;
}

/// The wheels of a vehicle built by these helpers.
inline WheelsParams& wheels_of(VehicleParams& p) { return std::get<WheelsParams>(p.running_gear); }
/// The wheels of a vehicle built by these helpers.
inline const WheelsParams& wheels_of(const VehicleParams& p) { return std::get<WheelsParams>(p.running_gear); }
/// The engine of a vehicle built by these helpers.
inline DieselEngineParams& engine_of(VehicleParams& p) { return std::get<DieselEngineParams>(p.driveline.prime_mover); }
/// The engine of a vehicle built by these helpers.
inline const DieselEngineParams& engine_of(const VehicleParams& p) { return std::get<DieselEngineParams>(p.driveline.prime_mover); }

/// What a calibration believes of the same truck (unladen 7.5 t, GVW 19 t), mapped as every
/// scenario maps its vehicle file (scenarios/scenario.hpp).
inline NominalVehicle truck_nominal() {
  VehicleModel model;
  model.unladen_mass_kg = 7500.0;
  model.max_mass_kg = 19000.0;
  model.params = truck_params();
  model.params.body.mass_kg = 7500.0;
  return nominal_vehicle(model);
}

}  // namespace wb::test
