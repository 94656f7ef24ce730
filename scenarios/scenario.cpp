#include "scenarios/scenario.hpp"

#include <algorithm>

namespace wb {

double max_payload_kg(const VehicleModel& v) {
  return std::min(2.0 * (v.max_mass_kg - v.unladen_mass_kg), 2e5 - v.unladen_mass_kg);
}

VehicleParams true_vehicle(const ScenarioSpec& scenario) {
  const TruthDeviation& d = scenario.truth;
  VehicleParams p{scenario.vehicle.body, scenario.vehicle.driveline};
  p.body.mass_kg = scenario.vehicle.unladen_mass_kg + d.payload_kg;
  p.body.rolling_resistance_coeff *= d.rolling_resistance_scale;
  p.body.drag_area_m2 *= d.drag_area_scale;
  p.driveline.final_drive_efficiency *= d.driveline_efficiency_scale;  // ≤ 1: the loader bounds the scale
  p.driveline.accessory_torque_nm += d.accessory_torque_nm;
  return p;
}

NominalVehicle nominal_vehicle(const VehicleModel& v) {
  NominalVehicle n;
  n.unladen_mass_kg = v.unladen_mass_kg;
  n.max_mass_kg = v.max_mass_kg;
  n.rolling_resistance_coeff = v.body.rolling_resistance_coeff;
  n.drag_area_m2 = v.body.drag_area_m2;
  n.air_density_kgpm3 = v.body.air_density_kgpm3;
  n.wheel_radius_m = v.body.wheel_radius_m;
  n.final_drive_ratio = v.driveline.final_drive_ratio;
  n.final_drive_efficiency = v.driveline.final_drive_efficiency;
  n.gear_ratios = v.driveline.gearbox.ratios;
  n.gear_efficiencies = v.driveline.gearbox.efficiencies;
  n.engine_inertia_kgm2 = v.driveline.engine.inertia_kgm2;
  n.gearbox_inertia_kgm2 = v.driveline.gearbox.inertia_kgm2;
  n.wheel_inertia_kgm2 = v.body.wheel_inertia_kgm2;
  n.reference_torque_nm = v.driveline.engine.reference_torque_nm;
  return n;
}

}  // namespace wb
