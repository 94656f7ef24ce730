#include "scenarios/scenario_writer.hpp"

#include <toml++/toml.h>

#include "core/units.hpp"
#include "road_profiles/road.hpp"

namespace wb {
namespace {

toml::array to_array(const std::vector<double>& values, double scale = 1.0) {
  toml::array a;
  for (const double v : values) a.push_back(v * scale);
  return a;
}

toml::table vehicle_table(const VehicleModel& v) {
  const EngineParams& e = v.driveline.engine;
  const GearboxParams& g = v.driveline.gearbox;
  const double rpm = 1.0 / kRpmToRadPerS;
  return toml::table{
      {"name", v.name},
      {"description", v.description},
      {"unladen_mass_kg", v.unladen_mass_kg},
      {"max_mass_kg", v.max_mass_kg},
      {"body", toml::table{{"rolling_resistance_coeff", v.body.rolling_resistance_coeff},
                           {"drag_area_m2", v.body.drag_area_m2},
                           {"air_density_kgpm3", v.body.air_density_kgpm3},
                           {"wheel_radius_m", v.body.wheel_radius_m},
                           {"wheel_inertia_kgm2", v.body.wheel_inertia_kgm2},
                           {"max_brake_force_n", v.body.max_brake_force_n}}},
      {"engine", toml::table{{"speed_rpm", to_array(e.speed_radps, rpm)},
                             {"full_load_torque_nm", to_array(e.full_load_torque_nm)},
                             {"friction_torque_nm", to_array(e.friction_torque_nm)},
                             {"idle_speed_rpm", e.idle_speed_radps * rpm},
                             {"launch_speed_rpm", e.launch_speed_radps * rpm},
                             {"inertia_kgm2", e.inertia_kgm2},
                             {"reference_torque_nm", e.reference_torque_nm}}},
      {"gearbox", toml::table{{"ratios", to_array(g.ratios)},
                              {"efficiencies", to_array(g.efficiencies)},
                              {"inertia_kgm2", g.inertia_kgm2},
                              {"shift_time_s", g.shift_time_s}}},
      {"final_drive", toml::table{{"ratio", v.driveline.final_drive_ratio},
                                  {"efficiency", v.driveline.final_drive_efficiency}}},
      {"accessories", toml::table{{"torque_nm", v.driveline.accessory_torque_nm}}},
      {"shift", toml::table{{"upshift_rpm", v.upshift_speed_radps * rpm}, {"downshift_rpm", v.downshift_speed_radps * rpm}}},
  };
}

toml::table bus_table(const BusOptions& bus) {
  toml::table t;
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    const MessageTiming& m = bus.messages[i];
    t.insert(std::string(j1939_message(static_cast<MessageIndex>(i)).key),
             toml::table{{"period_s", m.period_s}, {"phase_s", m.phase_s}, {"jitter_s", m.jitter_s},
                         {"drop_probability", m.drop_probability}});
  }
  return t;
}

}  // namespace

void write_resolved_scenario(std::ostream& out, const ScenarioSpec& s) {
  const double rpm = 1.0 / kRpmToRadPerS;
  const double kmh = 1.0 / kKmhToMps;
  const double pct = 1.0 / kPercent;
  std::vector<double> grade_pct;
  for (const double g : s.road_grade_rad) grade_pct.push_back(grade_rad_to_pct(g));
  toml::array estimators;
  for (const EstimatorSpec& e : s.estimators) {
    toml::table t{{"type", e.type}, {"name", e.name}};
    for (const auto& [key, value] : e.options) t.insert(key, value);
    estimators.push_back(std::move(t));
  }
  const SpeedProfileDriverParams& d = s.driver;
  const toml::table doc{
      {"scenario", toml::table{{"name", s.name},
                               {"tick_s", s.tick_s},
                               {"duration_s", s.duration_s},
                               {"seed", static_cast<std::int64_t>(s.seed)}}},
      {"vehicle", vehicle_table(s.vehicle)},
      {"truth", toml::table{{"payload_kg", s.truth.payload_kg},
                            {"rolling_resistance_scale", s.truth.rolling_resistance_scale},
                            {"drag_area_scale", s.truth.drag_area_scale},
                            {"driveline_efficiency_scale", s.truth.driveline_efficiency_scale},
                            {"accessory_torque_nm", s.truth.accessory_torque_nm}}},
      {"road", toml::table{{"distance_m", to_array(s.road_distance_m)}, {"grade_pct", to_array(grade_pct)}}},
      {"driver", toml::table{{"cycle", s.cycle_path},
                             {"speed_gain_per_s", d.speed_gain_per_s},
                             {"integral_gain_per_s2", d.integral_gain_per_s2},
                             {"accel_window_s", d.accel_window_s},
                             {"upshift_rpm", d.upshift_speed_radps * rpm},
                             {"downshift_rpm", d.downshift_speed_radps * rpm},
                             {"min_shift_interval_s", d.min_shift_interval_s},
                             {"stop_speed_kmh", d.stop_speed_mps * kmh},
                             {"hold_brake_demand", d.hold_brake_demand}}},
      {"sensors", toml::table{{"wheel_speed_sigma_kmh", s.sensors.wheel_speed_sigma_mps * kmh},
                              {"wheel_speed_bias_kmh", s.sensors.wheel_speed_bias_mps * kmh},
                              {"engine_speed_sigma_rpm", s.sensors.engine_speed_sigma_radps * rpm},
                              {"actual_torque_sigma_pct", s.sensors.actual_torque_sigma * pct},
                              {"actual_torque_bias_pct", s.sensors.actual_torque_bias * pct},
                              {"accelerator_pedal_sigma_pct", s.sensors.accelerator_pedal_sigma * pct}}},
      {"bus", bus_table(s.bus)},
      {"estimator", std::move(estimators)},
      {"metrics", toml::table{{"score_after_s", s.metrics.score_after_s}}},
      {"output", toml::table{{"trace_period_s", s.trace_period_s}}},
  };
  out << "# Resolved scenario: every default filled in, the vehicle inlined. weighbridge run reads it back.\n"
      << doc << "\n";
}

}  // namespace wb
