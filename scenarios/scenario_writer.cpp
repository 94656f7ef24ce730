#include "scenarios/scenario_writer.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/parameter_check.hpp"

#include "core/units.hpp"
#include "road_profiles/road.hpp"

namespace wb {
namespace {

toml::array to_array(const std::vector<double>& values, double si_per_unit = 1.0) {
  toml::array a;
  for (const double v : values) a.push_back(exact_in_units(v, si_per_unit));
  return a;
}

toml::table vehicle_table(const VehicleModel& v) {
  const EngineParams& e = v.driveline.engine;
  const GearboxParams& g = v.driveline.gearbox;
  const double rpm = kRpmToRadPerS;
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
                             {"idle_speed_rpm", exact_in_units(e.idle_speed_radps, rpm)},
                             {"launch_speed_rpm", exact_in_units(e.launch_speed_radps, rpm)},
                             {"inertia_kgm2", e.inertia_kgm2},
                             {"reference_torque_nm", e.reference_torque_nm}}},
      {"gearbox", toml::table{{"ratios", to_array(g.ratios)},
                              {"efficiencies", to_array(g.efficiencies)},
                              {"inertia_kgm2", g.inertia_kgm2},
                              {"shift_time_s", g.shift_time_s}}},
      {"final_drive", toml::table{{"ratio", v.driveline.final_drive_ratio},
                                  {"efficiency", v.driveline.final_drive_efficiency}}},
      {"accessories", toml::table{{"torque_nm", v.driveline.accessory_torque_nm}}},
      {"shift", toml::table{{"upshift_rpm", exact_in_units(v.upshift_speed_radps, rpm)}, {"downshift_rpm", exact_in_units(v.downshift_speed_radps, rpm)}}},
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

// A double in the fewest digits that read back to it (core/parameter_check.hpp), always with a
// decimal point or exponent so it stays a TOML float. toml++ itself writes 17 digits (0.1 → 0.10000000000000001).
std::string toml_float(double v) {
  std::string text = format_number(v);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";  // "n": inf and nan need no point
  return text;
}

void write_value(std::ostream& out, const toml::node& node) {
  if (const auto* f = node.as_floating_point()) {
    out << toml_float(f->get());
  } else if (const auto* a = node.as_array()) {
    out << "[";
    for (std::size_t i = 0; i < a->size(); ++i) {
      out << (i ? ", " : " ");
      write_value(out, *a->get(i));
    }
    out << (a->empty() ? "]" : " ]");
  } else if (const auto* s = node.as_string()) {
    out << *s;  // quoted and escaped by toml++
  } else if (const auto* i = node.as_integer()) {
    out << i->get();
  } else if (const auto* b = node.as_boolean()) {
    out << (b->get() ? "true" : "false");
  }
}

// Writes a table: its plain keys, then its sub-tables as [path.key], then arrays of tables as
// [[path.key]]. At the root, `order` fixes the order of the top-level tables.
void write_toml(std::ostream& out, const toml::table& table, const std::string& path,
                const std::vector<std::string>& order = {}) {
  std::vector<std::string> keys = order;
  for (const auto& [key, node] : table) {
    (void)node;
    if (std::find(keys.begin(), keys.end(), std::string(key.str())) == keys.end()) keys.emplace_back(key.str());
  }
  const auto full = [&](const std::string& key) { return path.empty() ? key : path + "." + key; };
  for (const std::string& key : keys) {
    const toml::node* node = table.get(key);
    if (!node || node->is_table() || node->is_array_of_tables()) continue;
    out << key << " = ";
    write_value(out, *node);
    out << "\n";
  }
  for (const std::string& key : keys) {
    const toml::node* node = table.get(key);
    if (!node) continue;
    if (const auto* sub = node->as_table()) {
      out << "\n[" << full(key) << "]\n";
      write_toml(out, *sub, full(key));
    } else if (node->is_array_of_tables()) {
      for (const toml::node& element : *node->as_array()) {
        out << "\n[[" << full(key) << "]]\n";
        write_toml(out, *element.as_table(), full(key));
      }
    }
  }
}

}  // namespace

void write_resolved_scenario(std::ostream& out, const ScenarioSpec& s) {
  const double rpm = kRpmToRadPerS;
  const double kmh = kKmhToMps;
  const double pct = kPercent;
  toml::array grade_pct;
  for (const double g : s.road_grade_rad) grade_pct.push_back(exact_file_value(g, grade_rad_to_pct, grade_pct_to_rad));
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
      {"road", toml::table{{"distance_m", to_array(s.road_distance_m)}, {"grade_pct", std::move(grade_pct)}}},
      {"driver", toml::table{{"cycle", s.cycle_path},
                             {"speed_gain_per_s", d.speed_gain_per_s},
                             {"integral_gain_per_s2", d.integral_gain_per_s2},
                             {"accel_window_s", d.accel_window_s},
                             {"upshift_rpm", exact_in_units(d.upshift_speed_radps, rpm)},
                             {"downshift_rpm", exact_in_units(d.downshift_speed_radps, rpm)},
                             {"min_shift_interval_s", d.min_shift_interval_s},
                             {"stop_speed_kmh", exact_in_units(d.stop_speed_mps, kmh)},
                             {"hold_brake_demand", d.hold_brake_demand}}},
      {"sensors", toml::table{{"wheel_speed_sigma_kmh", exact_in_units(s.sensors.wheel_speed_sigma_mps, kmh)},
                              {"wheel_speed_bias_kmh", exact_in_units(s.sensors.wheel_speed_bias_mps, kmh)},
                              {"engine_speed_sigma_rpm", exact_in_units(s.sensors.engine_speed_sigma_radps, rpm)},
                              {"actual_torque_sigma_pct", exact_in_units(s.sensors.actual_torque_sigma, pct)},
                              {"actual_torque_bias_pct", exact_in_units(s.sensors.actual_torque_bias, pct)},
                              {"accelerator_pedal_sigma_pct", exact_in_units(s.sensors.accelerator_pedal_sigma, pct)}}},
      {"bus", bus_table(s.bus)},
      {"estimator", std::move(estimators)},
      {"metrics", toml::table{{"score_after_s", s.metrics.score_after_s}}},
      {"output", toml::table{{"trace_period_s", s.trace_period_s}}},
  };
  out << "# Resolved scenario: every default filled in, the vehicle inlined. weighbridge run reads it back.\n";
  write_toml(out, doc, "", {"scenario", "vehicle", "truth", "road", "driver", "sensors", "bus", "estimator", "metrics", "output"});
}

}  // namespace wb
