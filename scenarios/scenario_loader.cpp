#include "scenarios/scenario_loader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "core/parameter_check.hpp"
#include "core/units.hpp"
#include "road_profiles/road.hpp"

namespace wb {
namespace {

constexpr double kDefaultTracePeriodS = 0.1;  // the trace period a scenario gets unless it says otherwise

// x is a whole multiple of step, up to rounding.
bool is_multiple(double x, double step) {
  const double n = x / step;
  return n >= 1.0 - 1e-9 && std::abs(n - std::round(n)) <= 1e-9 * std::max(1.0, n);
}

std::vector<double> scaled(std::vector<double> values, double factor) {
  for (double& v : values) v *= factor;
  return values;
}

// Breakpoints must increase; the table reader checked each value's range already.
void require_increasing(TomlTable& t, const std::string& key, const std::vector<double>& x) {
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (!(x[i] > x[i - 1])) throw InputError(t.where(key), "values must increase strictly (entry " + std::to_string(i) + ")");
  }
}

void require_same_size(TomlTable& t, const std::string& key, std::size_t size, const std::string& other,
                       std::size_t other_size) {
  if (size == other_size) return;
  throw InputError(t.where(key), "has " + std::to_string(size) + " entries; expected as many as '" + t.path_of(other) +
                                     "' (" + std::to_string(other_size) + ")");
}

template <typename Fn>
void read_table(TomlTable& parent, const std::string& key, Fn&& fn) {
  TomlTable t = parent.table(key);
  fn(t);
  t.finish();
}

template <typename Fn>
void read_optional_table(TomlTable& parent, const std::string& key, Fn&& fn) {
  if (auto t = parent.table_if(key)) {
    fn(*t);
    t->finish();
  }
}

// Runs a parameter struct's validate() and reports a failure at the table it was read from: the
// per-key ranges above are the first line, validate() sees what they cannot (combinations).
template <typename Fn>
void revalidate(const SourceLocation& where, Fn&& validate) {
  try {
    validate();
  } catch (const InputError& e) {
    throw InputError(where, e.what());
  }
}

void read_engine(TomlTable& t, EngineParams& e) {
  const std::vector<double> speed_rpm = t.numbers("speed_rpm", 0.0, 20000.0, "rpm", 2);
  require_increasing(t, "speed_rpm", speed_rpm);
  e.speed_radps = scaled(speed_rpm, kRpmToRadPerS);
  e.full_load_torque_nm = t.numbers("full_load_torque_nm", 0.0, 1e5, "N·m", 2);
  require_same_size(t, "full_load_torque_nm", e.full_load_torque_nm.size(), "speed_rpm", speed_rpm.size());
  e.friction_torque_nm = t.numbers("friction_torque_nm", 0.0, 1e4, "N·m", 2);
  require_same_size(t, "friction_torque_nm", e.friction_torque_nm.size(), "speed_rpm", speed_rpm.size());
  e.idle_speed_radps = t.number("idle_speed_rpm", speed_rpm.front(), speed_rpm.back(), "rpm") * kRpmToRadPerS;
  e.launch_speed_radps =
      t.number("launch_speed_rpm", e.idle_speed_radps / kRpmToRadPerS, speed_rpm.back(), "rpm") * kRpmToRadPerS;
  e.inertia_kgm2 = t.number("inertia_kgm2", 0.0, 100.0, "kg·m²");
  e.reference_torque_nm = t.number("reference_torque_nm", 1.0, 64255.0, "N·m");
}

void read_gearbox(TomlTable& t, GearboxParams& g) {
  g.ratios = t.numbers("ratios", 0.05, 50.0, "");
  g.efficiencies = t.numbers("efficiencies", 0.5, 1.0, "");
  require_same_size(t, "efficiencies", g.efficiencies.size(), "ratios", g.ratios.size());
  g.inertia_kgm2 = t.number("inertia_kgm2", 0.0, 100.0, "kg·m²");
  g.shift_time_s = t.number("shift_time_s", 0.0, 10.0, "s");
}

void read_road(TomlTable& t, ScenarioSpec& s) {
  if (t.has("distance_m")) {
    s.road_distance_m = t.numbers("distance_m", 0.0, 1e8, "m");
    require_increasing(t, "distance_m", s.road_distance_m);
    s.road_grade_rad = t.numbers("grade_pct", -40.0, 40.0, "%");
    require_same_size(t, "grade_pct", s.road_grade_rad.size(), "distance_m", s.road_distance_m.size());
    for (double& g : s.road_grade_rad) g = grade_pct_to_rad(g);
  } else {
    s.road_distance_m = {0.0};
    s.road_grade_rad = {grade_pct_to_rad(t.number_or("grade_pct", 0.0, -40.0, 40.0, "%"))};
  }
}

void read_truth(TomlTable& t, ScenarioSpec& s) {
  TruthDeviation& d = s.truth;
  d.payload_kg = t.number_or("payload_kg", d.payload_kg, 0.0, max_payload_kg(s.vehicle), "kg");
  d.rolling_resistance_scale = t.number_or("rolling_resistance_scale", d.rolling_resistance_scale, 0.2, 5.0, "");
  d.drag_area_scale = t.number_or("drag_area_scale", d.drag_area_scale, 0.2, 5.0, "");
  // The true efficiency must stay a fraction: the scale's upper end is 1 / nominal efficiency.
  const double max_scale = 1.0 / s.vehicle.driveline.final_drive_efficiency;
  d.driveline_efficiency_scale = t.number_or("driveline_efficiency_scale", d.driveline_efficiency_scale, 0.5, max_scale, "");
  d.accessory_torque_nm = t.number_or("accessory_torque_nm", d.accessory_torque_nm, 0.0, 1000.0, "N·m");
  revalidate(t.where("accessory_torque_nm"), [&] { true_vehicle(s).validate(); });
}

// The driver's shift speeds must lie where the engine runs and pulls: down at idle or above, up
// where the full-load torque is still positive (past it the engine never gets there under load).
void check_shift_speeds(TomlTable& t, const std::string& down_key, double down_rpm, const std::string& up_key,
                        double up_rpm, const EngineParams& engine) {
  const double idle_rpm = exact_in_units(engine.idle_speed_radps, kRpmToRadPerS);
  if (down_rpm < idle_rpm) {
    throw InputError(t.where(down_key), format_number(down_rpm) + " rpm is below the engine's idle speed (" +
                                            format_number(idle_rpm) + " rpm)");
  }
  const Engine map(engine);
  if (!(map.full_load_torque(up_rpm * kRpmToRadPerS) > 0.0)) {
    throw InputError(t.where(up_key), format_number(up_rpm) + " rpm is where the engine gives no full-load torque (its map " +
                                          "ends at " + format_number(exact_in_units(engine.speed_radps.back(), kRpmToRadPerS)) +
                                          " rpm); the driver would never reach it under load");
  }
}

void read_driver(TomlTable& t, ScenarioSpec& s) {
  SpeedProfileDriverParams& d = s.driver;
  s.cycle_path = resolve_path(t.file(), t.string("cycle"));
  if (std::filesystem::is_directory(s.cycle_path)) {
    throw InputError(t.where("cycle"), "'" + s.cycle_path + "' is a directory; expected a drive cycle file (t_s,speed_kmh)");
  }
  if (!std::filesystem::is_regular_file(s.cycle_path)) {
    throw InputError(t.where("cycle"), "cannot open the drive cycle '" + s.cycle_path +
                                           "' (paths are relative to the file that names them)");
  }
  s.cycle = std::make_shared<const DriveCycle>(DriveCycle::load_csv(s.cycle_path));
  d.speed_gain_per_s = t.number_or("speed_gain_per_s", d.speed_gain_per_s, 0.0, 100.0, "1/s");
  d.integral_gain_per_s2 = t.number_or("integral_gain_per_s2", d.integral_gain_per_s2, 0.0, 100.0, "1/s²");
  d.accel_window_s = t.number_or("accel_window_s", d.accel_window_s, 0.01, 10.0, "s");
  // Ranges in rpm from the rpm values themselves: converting back from rad/s would print 1500.0000000000002.
  const double down_rpm = t.number_or("downshift_rpm", exact_in_units(s.vehicle.downshift_speed_radps, kRpmToRadPerS),
                                      100.0, 20000.0, "rpm");
  const double up_rpm = t.number_or("upshift_rpm", exact_in_units(s.vehicle.upshift_speed_radps, kRpmToRadPerS),
                                    down_rpm, 20000.0, "rpm");
  check_shift_speeds(t, "downshift_rpm", down_rpm, "upshift_rpm", up_rpm, s.vehicle.driveline.engine);
  d.downshift_speed_radps = down_rpm * kRpmToRadPerS;
  d.upshift_speed_radps = up_rpm * kRpmToRadPerS;
  d.min_shift_interval_s = t.number_or("min_shift_interval_s", d.min_shift_interval_s, 0.0, 60.0, "s");
  d.stop_speed_mps = t.number_or("stop_speed_kmh", exact_in_units(d.stop_speed_mps, kKmhToMps), 0.0, 36.0, "km/h") * kKmhToMps;
  d.hold_brake_demand = t.number_or("hold_brake_demand", d.hold_brake_demand, 0.0, 1.0, "");
}

void read_sensors(TomlTable& t, SensorOptions& o) {
  for (const SensorOptionField& f : sensor_option_fields()) {
    if (t.has(f.key)) o.*f.member = t.number(f.key, f.lo, f.hi, f.unit) * f.si_per_unit;
  }
}

void read_bus(TomlTable& t, BusOptions& bus) {
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    const MessageSpec& spec = j1939_message(static_cast<MessageIndex>(i));
    read_optional_table(t, std::string(spec.key), [&](TomlTable& mt) {
      MessageTiming& timing = bus.messages[i];
      timing.period_s = mt.number_or("period_s", timing.period_s, 0.001, 10.0, "s");
      // Unless given, the phase keeps its share of the period, whatever period the file chose.
      const double phase_s = default_message_timing(static_cast<MessageIndex>(i), timing.period_s).phase_s;
      timing.phase_s = mt.number_or("phase_s", phase_s, 0.0, timing.period_s, "s");
      if (timing.phase_s >= timing.period_s) throw InputError(mt.where("phase_s"), "must be below period_s");
      timing.jitter_s = mt.number_or("jitter_s", timing.jitter_s, 0.0, 0.5 * timing.period_s, "s");
      if (timing.jitter_s >= 0.5 * timing.period_s) throw InputError(mt.where("jitter_s"), "must be below period_s / 2");
      timing.drop_probability = mt.number_or("drop_probability", timing.drop_probability, 0.0, 1.0, "");
    });
  }
  revalidate(t.where(""), [&] { bus.validate(); });
}

EstimatorSpec read_estimator(TomlTable& t, const VehicleModel& vehicle) {
  EstimatorSpec e;
  e.type = t.string("type");
  const EstimatorInfo* info = find_estimator(e.type);
  if (!info) {
    std::string known;
    for (const auto& i : estimator_catalog()) known += (known.empty() ? "" : ", ") + i.type;
    throw InputError(t.where("type"), "unknown estimator type '" + e.type + "'; known types: " + known);
  }
  e.name = t.string_or("name", e.type);
  // Names become CSV fields and column values: letters, digits, '_', '-' and '.' only.
  const bool plain = !e.name.empty() && std::all_of(e.name.begin(), e.name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
  });
  if (!plain) throw InputError(t.where("name"), "'" + e.name + "' may hold only letters, digits, '_', '-' and '.'");
  for (const EstimatorOption& o : info->options) {
    e.options[o.key] = t.number_or(o.key, o.default_value, o.min, o.max, "");
  }
  // Build it once: combinations the per-key ranges cannot express (p0 above its clamp, a cut-off
  // above Nyquist, a fraction where an integer is due) are reported here, at the table.
  try {
    make_estimator(e.type, e.name, e.options, nominal_vehicle(vehicle));
  } catch (const InputError& error) {
    throw InputError(t.where(""), error.what());
  }
  return e;
}

}  // namespace

std::string resolve_path(const std::string& file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
}

VehicleModel read_vehicle(TomlTable& v) {
  VehicleModel m;
  m.name = v.string("name");
  m.description = v.string_or("description", "");
  m.unladen_mass_kg = v.number("unladen_mass_kg", 100.0, 200000.0, "kg");
  m.max_mass_kg = v.number("max_mass_kg", m.unladen_mass_kg, 200000.0, "kg");
  read_table(v, "body", [&](TomlTable& t) {
    BodyParams& b = m.body;
    b.mass_kg = m.unladen_mass_kg;
    b.rolling_resistance_coeff = t.number("rolling_resistance_coeff", 0.0, 0.1, "");
    b.drag_area_m2 = t.number("drag_area_m2", 0.0, 50.0, "m²");
    b.air_density_kgpm3 = t.number("air_density_kgpm3", 0.5, 2.0, "kg/m³");
    b.wheel_radius_m = t.number("wheel_radius_m", 0.1, 2.0, "m");
    b.wheel_inertia_kgm2 = t.number("wheel_inertia_kgm2", 0.0, 1000.0, "kg·m²");
    b.max_brake_force_n = t.number("max_brake_force_n", 1.0, 2e6, "N");
    revalidate(t.where(""), [&] { b.validate(); });
  });
  // The loaders' ranges are the first line; each part's validate() then sees what a part cannot
  // mean as a whole (no torque at idle, ratios out of order), reported at the part's table.
  read_table(v, "engine", [&](TomlTable& t) {
    read_engine(t, m.driveline.engine);
    revalidate(t.where(""), [&] { m.driveline.engine.validate(); });
  });
  read_table(v, "gearbox", [&](TomlTable& t) {
    read_gearbox(t, m.driveline.gearbox);
    revalidate(t.where(""), [&] { m.driveline.gearbox.validate(); });
  });
  read_table(v, "final_drive", [&](TomlTable& t) {
    m.driveline.final_drive_ratio = t.number("ratio", 0.1, 50.0, "");
    m.driveline.final_drive_efficiency = t.number("efficiency", 0.5, 1.0, "");
  });
  read_optional_table(v, "accessories", [&](TomlTable& t) {
    m.driveline.accessory_torque_nm = t.number_or("torque_nm", 0.0, 0.0, 1e4, "N·m");
    revalidate(t.where("torque_nm"), [&] { m.driveline.validate(); });
  });
  read_table(v, "shift", [&](TomlTable& t) {
    const double down_rpm = t.number("downshift_rpm", 100.0, 20000.0, "rpm");
    const double up_rpm = t.number("upshift_rpm", down_rpm, 20000.0, "rpm");
    check_shift_speeds(t, "downshift_rpm", down_rpm, "upshift_rpm", up_rpm, m.driveline.engine);
    m.downshift_speed_radps = down_rpm * kRpmToRadPerS;
    m.upshift_speed_radps = up_rpm * kRpmToRadPerS;
  });
  v.finish();
  revalidate(v.where(""), [&] { VehicleParams{m.body, m.driveline}.validate(); });
  return m;
}

ScenarioSpec read_scenario(TomlTable& root) {
  ScenarioSpec s;
  s.source_file = root.file();
  double duration_s = 0.0;
  SourceLocation duration_key;
  read_table(root, "scenario", [&](TomlTable& t) {
    s.name = t.string("name");
    s.tick_s = t.number_or("tick_s", s.tick_s, 1e-4, 0.01, "s");  // 10 ms or less (docs/conventions.md, Time)
    duration_s = t.number_or("duration_s", 0.0, 0.0, DriveCycle::kMaxDurationS, "s");
    duration_key = t.where("duration_s");
    s.seed = static_cast<std::uint64_t>(t.integer_or("seed", 1, 0, std::numeric_limits<long long>::max()));
    if (t.has("vehicle") == root.has("vehicle")) {
      throw InputError(t.where(""), "give the vehicle either as 'scenario.vehicle = \"file.toml\"' or as an inline [vehicle] table, once");
    }
    if (t.has("vehicle")) {
      const std::string path = resolve_path(t.file(), t.string("vehicle"));
      const toml::table doc = parse_toml_file(path, t.where("vehicle"));
      TomlTable file_root(doc, path, "");
      TomlTable vehicle = file_root.table("vehicle");
      s.vehicle = read_vehicle(vehicle);
      file_root.finish();
    }
  });
  if (auto v = root.table_if("vehicle")) s.vehicle = read_vehicle(*v);
  read_optional_table(root, "truth", [&](TomlTable& t) { read_truth(t, s); });
  read_optional_table(root, "road", [&](TomlTable& t) { read_road(t, s); });
  if (s.road_distance_m.empty()) {
    s.road_distance_m = {0.0};
    s.road_grade_rad = {0.0};
  }
  read_table(root, "driver", [&](TomlTable& t) { read_driver(t, s); });
  if (duration_s > 0.0) {
    if (!is_multiple(duration_s, s.tick_s)) {
      throw InputError(duration_key, "duration_s = " + format_number(duration_s) + " is not a whole number of ticks of " +
                                         format_number(s.tick_s) + " s");
    }
    s.duration_s = duration_s;
  } else {  // the cycle's length (bounded like the key by the cycle reader), in the whole ticks that cover it
    s.duration_s = std::ceil(s.cycle->duration_s() / s.tick_s - 1e-9) * s.tick_s;
  }
  read_optional_table(root, "sensors", [&](TomlTable& t) {
    read_sensors(t, s.sensors);
    revalidate(t.where(""), [&] { s.sensors.validate(); });
  });
  read_optional_table(root, "bus", [&](TomlTable& t) { read_bus(t, s.bus); });
  for (TomlTable& t : root.tables("estimator")) {
    s.estimators.push_back(read_estimator(t, s.vehicle));
    for (std::size_t i = 0; i + 1 < s.estimators.size(); ++i) {
      if (s.estimators[i].name == s.estimators.back().name) {
        throw InputError(t.where("name"), "estimator name '" + s.estimators.back().name + "' is used twice; give each a distinct name");
      }
    }
    t.finish();
  }
  if (s.estimators.empty()) throw InputError(root.where(""), "no [[estimator]] given; a scenario needs at least one");
  read_optional_table(root, "metrics", [&](TomlTable& t) {
    s.metrics.score_after_s = t.number_or("score_after_s", s.metrics.score_after_s, 0.0, s.duration_s - s.tick_s, "s");
  });
  // Unless given, traces are written every whole number of ticks nearest 0.1 s (every 33 ticks of 3 ms).
  s.trace_period_s = std::max(1.0, std::round(kDefaultTracePeriodS / s.tick_s)) * s.tick_s;
  read_optional_table(root, "output", [&](TomlTable& t) {
    s.trace_period_s = t.number_or("trace_period_s", s.trace_period_s, s.tick_s, 100.0, "s");
    if (!is_multiple(s.trace_period_s, s.tick_s)) {
      throw InputError(t.where("trace_period_s"), format_number(s.trace_period_s) + " s is not a whole number of ticks of " +
                                                      format_number(s.tick_s) + " s (scenario.tick_s)");
    }
  });
  root.finish();

  s.driver.mass_kg = s.vehicle.unladen_mass_kg + s.truth.payload_kg;  // the driver knows what was loaded
  s.driver.rolling_resistance_coeff = s.vehicle.body.rolling_resistance_coeff;
  s.driver.drag_area_m2 = s.vehicle.body.drag_area_m2;
  s.driver.air_density_kgpm3 = s.vehicle.body.air_density_kgpm3;
  s.driver.max_brake_force_n = s.vehicle.body.max_brake_force_n;
  s.driver.engine_speed_per_speed.clear();
  for (const double ratio : s.vehicle.driveline.gearbox.ratios) {
    s.driver.engine_speed_per_speed.push_back(ratio * s.vehicle.driveline.final_drive_ratio / s.vehicle.body.wheel_radius_m);
  }
  revalidate(root.where("driver"), [&] { s.driver.validate(); });
  return s;
}

ScenarioSpec load_scenario(const std::string& path) {
  const toml::table doc = parse_toml_file(path);
  TomlTable root(doc, path, "");
  return read_scenario(root);
}

}  // namespace wb
