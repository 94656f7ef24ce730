#include "scenarios/replay.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <utility>

#include "can/dbc_reader.hpp"
#include "can/log_file.hpp"
#include "core/error.hpp"
#include "core/interrupt.hpp"
#include "core/parameter_check.hpp"
#include "core/staged_directory.hpp"
#include "core/units.hpp"
#include "estimators/estimator_registry.hpp"
#include "scenarios/estimator_bank.hpp"
#include "scenarios/run_directory.hpp"
#include "scenarios/scenario_loader.hpp"
#include "scenarios/toml_reader.hpp"

namespace wb {
namespace {

constexpr double kStandardGravity = 9.80665;  // the "g" of an accelerometer's datasheet [m/s²]
constexpr double kMetrePerFoot = 0.3048;
constexpr double kMpsPerMph = 0.44704;
constexpr double kKgPerTonne = 1000.0;
constexpr double kKgPerPound = 0.45359237;
constexpr double kMaxTicks = 1e9;  // a tick of 0.01 s: 116 days of log

// The units a log's signal may be in for an input of SI unit `si`, with their SI value per unit.
const std::vector<std::pair<std::string, double>>& accepted_units(const std::string& si) {
  static const std::map<std::string, std::vector<std::pair<std::string, double>>> table = {
      {"m/s", {{"m/s", 1.0}, {"km/h", kKmhToMps}, {"kph", kKmhToMps}, {"mph", kMpsPerMph}}},
      {"rad/s", {{"rad/s", 1.0}, {"rpm", kRpmToRadPerS}, {"1/min", kRpmToRadPerS}}},
      {"1", {{"", 1.0}, {"1", 1.0}, {"%", kPercent}}},
      {"N*m", {{"N*m", 1.0}, {"Nm", 1.0}, {"N.m", 1.0}, {"N·m", 1.0}}},
      {"m/s^2", {{"m/s^2", 1.0}, {"m/s2", 1.0}, {"m/s²", 1.0}, {"g", kStandardGravity}}},
      {"m", {{"m", 1.0}, {"ft", kMetrePerFoot}}},
      {"deg", {{"deg", 1.0}, {"°", 1.0}, {"rad", 1.0 / kDegToRad}}},
      {"kg", {{"kg", 1.0}, {"t", kKgPerTonne}, {"lb", kKgPerPound}}},
  };
  const auto it = table.find(si);
  WB_CHECK(it != table.end(), "no units known for the SI unit '" + si + "'");
  return it->second;
}

std::string unit_list(const std::string& si) {
  std::string out;
  for (const auto& [unit, factor] : accepted_units(si)) out += (out.empty() ? "'" : ", '") + unit + "'";
  return out;
}

// "any", or an SA 0..253.
int read_source_address(TomlTable& t) {
  if (!t.has("source_address")) return DecoderOptions::kCatalogSender;
  if (t.holds_string("source_address")) {
    if (t.string("source_address") != "any") throw InputError(t.where("source_address"), "expected an SA 0..253 or \"any\"");
    return DecoderOptions::kAnySender;
  }
  return static_cast<int>(t.integer("source_address", 0, DecoderOptions::kMaxSourceAddress));
}

SignalSpec* find_signal(MessageSpec& m, const std::string& name) {
  for (SignalSpec& s : m.signals) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

nlohmann::json metrics_json(const ReplayOptions& o, const ReplayResult& r) {
  nlohmann::json j;
  j["log"] = o.log_path;
  j["dbc"] = o.dbc_path;
  j["map"] = o.map_path;
  j["vehicle"] = o.vehicle_path;
  j["estimators_file"] = o.estimators_path;
  j["frames"] = r.frames;
  j["skipped_lines"] = r.skipped_lines;
  j["unknown_frames"] = r.unknown_frames;
  j["duration_s"] = r.duration_s;
  j["true_mass_kg"] = o.true_mass_kg ? nlohmann::json(*o.true_mass_kg) : nlohmann::json(nullptr);
  j["grade_reference"] = o.grade_reference_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.grade_reference_path);
  j["estimators"] = estimators_json(r.estimator_names, r.metrics);
  return j;
}

}  // namespace

SignalMap load_signal_map(const std::string& path) {
  const toml::table doc = parse_toml_file(path);
  TomlTable root(doc, path, "");
  return read_signal_map(root);
}

SignalMap read_signal_map(TomlTable& root) {
  SignalMap map;
  map.path = root.file();
  TomlTable inputs = root.table("inputs");
  for (const SignalName input : bus_signal::all()) {
    auto t = inputs.table_if(std::string(input.name));
    if (!t) continue;
    SignalMapEntry e;
    e.input = input.name;
    e.where = t->where("");
    e.message = t->string("message");
    e.signal = t->string("signal");
    e.unit = t->string_or("unit", "");
    const auto& units = accepted_units(std::string(input.unit));
    if (std::none_of(units.begin(), units.end(), [&](const auto& u) { return u.first == e.unit; })) {
      throw InputError(t->where("unit"), "'" + e.unit + "' is not a unit of " + e.input + " [" + std::string(input.unit) +
                                             "]; expected one of " + unit_list(std::string(input.unit)));
    }
    e.source_address = read_source_address(*t);
    t->finish();
    map.inputs.push_back(std::move(e));
  }
  inputs.finish();
  root.finish();
  if (map.inputs.empty()) throw InputError(root.where("inputs"), "maps no input; an estimator needs at least wheel_speed and a torque");
  return map;
}

MessageCatalog mapped_catalog(const MessageCatalog& dbc, const SignalMap& map, DecoderOptions& decoder) {
  std::vector<MessageSpec> messages = dbc.messages();
  for (MessageSpec& m : messages) {
    for (SignalSpec& s : m.signals) s.signal.clear();  // a DBC's signals feed nothing unless mapped
  }
  for (const SignalMapEntry& e : map.inputs) {
    const auto m = std::find_if(messages.begin(), messages.end(), [&](const MessageSpec& x) { return x.name == e.message; });
    if (m == messages.end()) throw InputError(e.where, "the DBC has no message '" + e.message + "'");
    SignalSpec* s = find_signal(*m, e.signal);
    if (s == nullptr) throw InputError(e.where, "message '" + e.message + "' of the DBC has no signal '" + e.signal + "'");
    if (!s->signal.empty()) throw InputError(e.where, e.message + "." + e.signal + " already feeds " + s->signal);
    const SignalName input = *std::find_if(bus_signal::all().begin(), bus_signal::all().end(),
                                           [&](const SignalName& n) { return n.name == e.input; });
    s->signal = e.input;
    s->signal_unit = input.unit;
    const auto& units = accepted_units(std::string(input.unit));
    s->to_si = std::find_if(units.begin(), units.end(), [&](const auto& u) { return u.first == e.unit; })->second;
    if (e.source_address != DecoderOptions::kCatalogSender) {
      if (!dbc.j1939()) throw InputError(e.where, "a source address needs a J1939 DBC; this one is not");
      decoder.set(input, e.source_address);
    }
  }
  return MessageCatalog(dbc.name(), dbc.j1939(), std::move(messages));
}

void ReplayOptions::validate() const {
  require_in("--tick-s", tick_s, Interval::closed(1e-4, 1.0));
  require_in("--trace-period-s", trace_period_s, Interval::closed(tick_s, 100.0));
  require_in("--score-after-s", score_after_s, Interval::closed(0.0, 1e7));
  if (true_mass_kg) require_in("--true-mass-kg", *true_mass_kg, Interval::closed(1.0, 1e6));
  require_input(grade_reference_path.empty() || true_mass_kg,
                "--grade-reference scores the grade beside the mass: give the --true-mass-kg of the weighbridge ticket too");
  require_input(!estimators.empty() || !estimators_path.empty(), "give at least one --estimator or an --estimators file");
  for (std::size_t i = 0; i < estimators.size(); ++i) {
    std::string known;
    for (const EstimatorInfo& e : estimator_catalog()) known += (known.empty() ? "" : ", ") + e.type;
    require_input(find_estimator(estimators[i]) != nullptr, "unknown estimator '" + estimators[i] + "'; known: " + known);
    require_input(std::count(estimators.begin(), estimators.end(), estimators[i]) == 1,
                  "estimator '" + estimators[i] + "' is given twice");
  }
}

namespace {

std::optional<GradeReference> load_grade_reference(const ReplayOptions& options) {
  if (options.grade_reference_path.empty()) return std::nullopt;
  return GradeReference::load(options.grade_reference_path);
}

// replay() once the options are checked and the grade reference (if any) read.
ReplayResult replay_checked(const ReplayOptions& options, const GradeReference* grade_reference, std::ostream& estimates_csv) {
  const SignalMap map = load_signal_map(options.map_path);
  DecoderOptions decoder;
  const MessageCatalog catalog = mapped_catalog(read_dbc_file(options.dbc_path), map, decoder);
  const VehicleModel vehicle = load_vehicle(options.vehicle_path);
  const NominalVehicle nominal = nominal_vehicle(vehicle);
  std::vector<EstimatorSpec> specs;
  if (!options.estimators_path.empty()) specs = load_estimators(options.estimators_path, vehicle);
  for (const std::string& type : options.estimators) {
    require_input(std::none_of(specs.begin(), specs.end(), [&](const EstimatorSpec& e) { return e.name == type; }),
                  "estimator '" + type + "' is named twice");
    specs.push_back({type, type, {}});
  }
  LogFile log(options.log_path);

  ReplayResult result;
  CanFrame frame;
  bool more = log.next(frame);
  // Ticks count from 0 as the closed loop's do, starting at the log's first one (a real log's
  // times are seconds since 1970).
  const double tick = options.tick_s;
  const long long first_tick = more ? static_cast<long long>(std::floor(frame.t_s / tick)) : 0;
  MetricsOptions metrics;
  metrics.score_after_s = static_cast<double>(first_tick) * tick + options.score_after_s;
  EstimatorBank bank(catalog, decoder, specs, nominal, metrics);
  result.estimator_names = bank.names();
  estimates_csv << estimates_csv_header();
  const long long trace_every = std::max(1LL, std::llround(options.trace_period_s / tick));
  TruthSample truth;
  truth.mass_kg = options.true_mass_kg.value_or(std::numeric_limits<double>::quiet_NaN());
  truth.grade_rad = std::numeric_limits<double>::quiet_NaN();  // without a reference, never scored
  truth.rolling_resistance_coeff = std::numeric_limits<double>::quiet_NaN();  // a log has no true one
  for (long long n = first_tick + 1; more; ++n) {
    check_interrupt();
    const double t_end = static_cast<double>(n) * tick;
    while (more && frame.t_s <= t_end) {
      bank.on_frame(frame);
      more = log.next(frame);
      // a jump far ahead (a logger's clock reset, relative times then absolute ones) is refused at once
      if (more && frame.t_s / tick - static_cast<double>(first_tick) > kMaxTicks) {
        throw InputError(SourceLocation{options.log_path, static_cast<int>(log.reader().line()), 0, ""},
                         fmt::format("the frame at {} s lies more than {} ticks after the log's first", frame.t_s, kMaxTicks));
      }
    }
    truth.t_s = t_end;
    if (grade_reference) truth.grade_rad = grade_reference->grade_rad_at(t_end);  // NaN outside its rows
    bank.on_tick(t_end, truth, n % trace_every == 0 ? &estimates_csv : nullptr);
    result.duration_s = t_end;
  }
  result.frames = log.reader().frames();
  result.skipped_lines = log.reader().skipped_lines();
  result.bad_lines = log.reader().bad_lines();
  result.unknown_frames = bank.decoder().unknown_frames();
  if (options.true_mass_kg) result.metrics = bank.metrics();
  return result;
}

}  // namespace

ReplayResult replay(const ReplayOptions& options, std::ostream& estimates_csv) {
  options.validate();
  const std::optional<GradeReference> grade_reference = load_grade_reference(options);
  return replay_checked(options, grade_reference ? &*grade_reference : nullptr, estimates_csv);
}

ReplayResult replay_to_directory(const ReplayOptions& options, const std::string& directory) {
  options.validate();
  const std::optional<GradeReference> grade_reference = load_grade_reference(options);  // before anything is written
  StagedDirectory dir(directory, {"estimates.csv", "metrics.json"});
  std::ofstream estimates = dir.open("estimates.csv");
  const ReplayResult result = replay_checked(options, grade_reference ? &*grade_reference : nullptr, estimates);
  dir.close(estimates, "estimates.csv");
  dir.write("metrics.json", [&](std::ostream& out) { out << metrics_json(options, result).dump(2) << '\n'; });
  dir.commit();
  return result;
}

}  // namespace wb
