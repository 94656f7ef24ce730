// Replay of recorded logs: a log the simulator wrote gives its run's estimates bit for bit, in
// either log format; the map file's mistakes are named where they are.

#include "scenarios/replay.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "can/asc_log.hpp"
#include "can/candump_log.hpp"
#include "core/units.hpp"
#include "scenarios/run_directory.hpp"
#include "scenarios/scenario_loader.hpp"
#include "tests/support/temp_dir.hpp"

namespace wb {
namespace {

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

nlohmann::json json_of(const std::string& path) { return nlohmann::json::parse(std::ifstream(path)); }

struct Recorded {
  ScenarioSpec scenario;
  double true_mass_kg;
};

// A shipped scenario run into dir.
Recorded record(const std::string& name, const test::TempDir& dir) {
  Recorded r{load_scenario(test::library_dir() + "/" + name + ".toml"), 0.0};
  run_to_directory(r.scenario, dir.file("run"));
  r.true_mass_kg = json_of(dir.file("run/metrics.json"))["true_mass_kg"];
  return r;
}

ReplayOptions options_for(const Recorded& r, const test::TempDir& dir, const std::string& map, const std::string& vehicle) {
  ReplayOptions o;
  o.log_path = dir.file("run/bus.log");
  o.dbc_path = dir.file("run/bus.dbc");
  o.map_path = test::library_dir() + "/maps/" + map + ".toml";
  o.vehicle_path = test::library_dir() + "/vehicles/" + vehicle + ".toml";
  o.estimators_path = r.scenario.source_file;  // the run's own estimators, with their options
  o.tick_s = r.scenario.tick_s;
  o.trace_period_s = r.scenario.trace_period_s;
  o.true_mass_kg = r.true_mass_kg;
  o.score_after_s = r.scenario.metrics.score_after_s;
  return o;
}

// Every row the replay wrote is the run's row of that time, character for character, and the
// replay ends within a trace period of the run; the final error is the same double.
void check_same_estimates(const test::TempDir& dir, const std::string& replay_dir) {
  const std::vector<std::string> run = lines(dir.file("run/estimates.csv")), replayed = lines(replay_dir + "/estimates.csv");
  REQUIRE(replayed.size() > 1000);
  CHECK(replayed.size() <= run.size());
  CHECK(replayed.size() + 1 >= run.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < replayed.size(); ++i) differ += replayed[i] != run[i] ? 1 : 0;
  CHECK(differ == 0);
  const double run_error = json_of(dir.file("run/metrics.json"))["estimators"]["rls_mff"]["final_mass_error_pct"];
  const double replay_error = json_of(replay_dir + "/metrics.json")["estimators"]["rls_mff"]["final_mass_error_pct"];
  CHECK(replay_error == run_error);
}

TEST_CASE("replay: a log the simulator wrote gives the run's estimates bit for bit", "[replay]") {
  const struct {
    const char* scenario;
    const char* map;
    const char* vehicle;
  } cases[] = {{"truck_udds_hdv", "j1939_truck", "truck_4x2_19t"}, {"shuttle_ocbc", "shuttle_ev", "shuttle_ev"}};
  for (const auto& c : cases) {
    INFO(c.scenario);
    test::TempDir dir;
    const Recorded r = record(c.scenario, dir);
    const ReplayResult result = replay_to_directory(options_for(r, dir, c.map, c.vehicle), dir.file("replay"));
    CHECK(result.skipped_lines == 0);
    CHECK(result.unknown_frames == 0);
    CHECK(result.frames == json_of(dir.file("run/metrics.json"))["frames"]);
    check_same_estimates(dir, dir.file("replay"));
  }
}

TEST_CASE("replay: the same log as Vector ASC gives the same estimates", "[replay]") {
  test::TempDir dir;
  const Recorded r = record("truck_udds_hdv", dir);
  {
    std::ifstream candump(dir.file("run/bus.log"));
    CandumpReader reader(candump, "bus.log");
    std::ofstream asc(dir.file("bus.asc"));
    AscWriter writer(asc);
    CanFrame f;
    while (reader.next(f)) writer.write(f);
  }
  ReplayOptions o = options_for(r, dir, "j1939_truck", "truck_4x2_19t");
  o.log_path = dir.file("bus.asc");
  replay_to_directory(o, dir.file("replay"));
  check_same_estimates(dir, dir.file("replay"));
}

TEST_CASE("replay: bad lines of a log are skipped and counted, the frames around them kept", "[replay]") {
  test::TempDir dir;
  const Recorded r = record("truck_udds_hdv", dir);
  const std::vector<std::string> log = lines(dir.file("run/bus.log"));
  {
    std::ofstream damaged(dir.file("damaged.log"));
    for (std::size_t i = 0; i < log.size(); ++i) damaged << (i == 5000 ? "(garbage) can0 1#\n" : "") << log[i] << '\n';
    damaged << "(0000000001.000000) can0 18FEF100#FFFFFFFFFFFFFFFF\n";  // back in time
  }
  ReplayOptions o = options_for(r, dir, "j1939_truck", "truck_4x2_19t");
  o.log_path = dir.file("damaged.log");
  const ReplayResult result = replay_to_directory(o, dir.file("replay"));
  CHECK(result.skipped_lines == 2);
  REQUIRE(result.bad_lines.size() == 2);
  CHECK(result.bad_lines[0].where().line == 5001);
  CHECK(result.frames == log.size());
  check_same_estimates(dir, dir.file("replay"));
}

TEST_CASE("replay: a jump far ahead in a log's times is refused at once, with its line", "[replay]") {
  test::TempDir dir;
  const Recorded r = record("truck_udds_hdv", dir);
  ReplayOptions o = options_for(r, dir, "j1939_truck", "truck_4x2_19t");
  o.log_path = dir.write("jump.log", "(0.000000) can0 18FEF100#FFFFFFFFFFFFFFFF\n(0.100000) can0 18FEF100#FFFFFFFFFFFFFFFF\n"
                                     "(1717747200.000000) can0 18FEF100#FFFFFFFFFFFFFFFF\n");
  std::ostringstream out;
  CHECK_THROWS_WITH(replay(o, out), Catch::EndsWith("jump.log:3: the frame at 1717747200 s lies more than 1000000000 ticks after the log's first"));
}

TEST_CASE("replay: the map file's mistakes are named with their file, line and key", "[replay]") {
  test::TempDir dir;
  const Recorded r = record("truck_udds_hdv", dir);
  const auto refused = [&](const std::string& map_text) {
    ReplayOptions o = options_for(r, dir, "j1939_truck", "truck_4x2_19t");
    o.map_path = dir.write("map.toml", map_text);
    std::ostringstream out;
    try {
      replay(o, out);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string speed = "[inputs.wheel_speed]\nmessage = \"CCVS1\"\nsignal = \"WheelBasedVehicleSpeed\"\nunit = \"km/h\"\n";
  const std::string torque = "[inputs.actual_engine_torque]\nmessage = \"EEC1\"\nsignal = \"ActualEnginePercentTorque\"\nunit = \"%\"\n";
  CHECK_THAT(refused(speed + "[inputs.wheel_sped]\nmessage = \"CCVS1\"\nsignal = \"X\"\n"),
             Catch::Contains("map.toml") && Catch::Contains("wheel_sped"));
  CHECK_THAT(refused("[inputs.wheel_speed]\nmessage = \"CCVS2\"\nsignal = \"WheelBasedVehicleSpeed\"\nunit = \"km/h\"\n"),
             Catch::Contains("map.toml:1") && Catch::Contains("the DBC has no message 'CCVS2'"));
  CHECK_THAT(refused("[inputs.wheel_speed]\nmessage = \"CCVS1\"\nsignal = \"Speed\"\nunit = \"km/h\"\n"),
             Catch::Contains("message 'CCVS1' of the DBC has no signal 'Speed'"));
  CHECK_THAT(refused("[inputs.wheel_speed]\nmessage = \"CCVS1\"\nsignal = \"WheelBasedVehicleSpeed\"\nunit = \"furlong/fortnight\"\n"),
             Catch::Contains("map.toml:4") && Catch::Contains("'furlong/fortnight' is not a unit of wheel_speed [m/s]") &&
                 Catch::Contains("'km/h'"));
  CHECK_THAT(refused(speed + "source_address = 300\n"), Catch::Contains("inputs.wheel_speed.source_address"));
  CHECK_THAT(refused(speed + "source_address = \"every\"\n"), Catch::Contains("expected an SA 0..253 or \"any\""));
  CHECK_THAT(refused(speed + "[inputs.vehicle_speed]\nmessage = \"CCVS1\"\nsignal = \"WheelBasedVehicleSpeed\"\nunit = \"km/h\"\n"),
             Catch::Contains("CCVS1.WheelBasedVehicleSpeed already feeds wheel_speed"));
  CHECK_THAT(refused("title = \"no inputs\"\n"), Catch::Contains("inputs"));
  // a map that leaves out what the estimator cannot do without
  CHECK_THAT(refused(torque), Catch::Contains("needs the signal wheel_speed [m/s]"));
  CHECK(refused(speed + torque + "[inputs.current_gear]\nmessage = \"ETC2\"\nsignal = \"TransCurrentGear\"\n") == "accepted");
}

// truth.csv's columns by name, one vector of numbers each.
std::map<std::string, std::vector<double>> truth_columns(const std::string& path) {
  const std::vector<std::string> rows = lines(path);
  std::vector<std::string> names;
  std::stringstream header(rows.at(0));
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<double>> columns;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::stringstream row(rows[i]);
    std::string field;
    for (std::size_t c = 0; c < names.size() && std::getline(row, field, ','); ++c) columns[names[c]].push_back(std::stod(field));
  }
  return columns;
}

// The run's grade RMS over the ticks a replay of its log scores. The replay ends at the tick of the
// log's last frame, so the run's last tick or two, when no frame came, are scored by the run alone;
// each must be a trace row, whose estimate and truth estimates.csv and truth.csv hold. With N valid
// scored ticks and the errors e_k of the d ticks the replay lacks,
//   RMS'² = (N·RMS² − Σ e_k²) / (N − d);
// the files print grades to 1e-7 rad, so each e_k is known to 1e-7 rad and RMS' to Σ|e_k|·1e-7/(N·RMS').
struct RunGrade {
  double rms_deg = 0.0;       // over the replay's ticks [deg]
  double rounding_deg = 0.0;  // its uncertainty from the files' rounding [deg]
};
RunGrade run_grade_over_replay_ticks(const test::TempDir& dir, const Recorded& r, double replay_end_s) {
  const nlohmann::json m = json_of(dir.file("run/metrics.json"))["estimators"]["rls_mff"];
  const double tick = r.scenario.tick_s;
  const long long ticks = std::llround(r.scenario.duration_s / tick);
  long long scored = 0;
  std::vector<double> lacking_s;
  for (long long k = 1; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * tick;  // as both loops compute it
    scored += t >= r.scenario.metrics.score_after_s ? 1 : 0;
    if (t > replay_end_s + 0.5 * tick) lacking_s.push_back(t);
  }
  REQUIRE(lacking_s.size() <= 2);
  const double n = std::round(m["valid_share"].get<double>() * static_cast<double>(scored));
  const std::map<std::string, std::vector<double>> truth = truth_columns(dir.file("run/truth.csv"));
  double sum_sq = 0.0, sum_abs = 0.0;
  for (const double t : lacking_s) {
    std::size_t row = 0;
    while (row < truth.at("t_s").size() && std::abs(truth.at("t_s")[row] - t) > 1e-6) ++row;
    REQUIRE(row < truth.at("t_s").size());  // a trace row
    const std::string estimate = lines(dir.file("run/estimates.csv")).at(row + 1);  // one estimator: the same row
    std::vector<std::string> f;
    std::stringstream in(estimate);
    for (std::string x; std::getline(in, x, ',');) f.push_back(x);
    REQUIRE(std::abs(std::stod(f.at(0)) - t) < 1e-6);
    REQUIRE(f.at(6) == "1");  // grade_valid, so the run scored it
    const double e = (std::stod(f.at(3)) - truth.at("grade_rad")[row]) / kDegToRad;
    sum_sq += e * e;
    sum_abs += std::abs(e);
  }
  const double rms = m["grade_rms_error_deg"];
  RunGrade g;
  g.rms_deg = std::sqrt((n * rms * rms - sum_sq) / (n - static_cast<double>(lacking_s.size())));
  g.rounding_deg = sum_abs * (1e-7 / kDegToRad) / (n * g.rms_deg);
  return g;
}

TEST_CASE("replay: a grade reference from the run's truth scores the grade as the run does", "[replay]") {
  // The truck on the road that climbs and falls (0 → 2 % → −1.5 % → 0 over 9 km).
  test::TempDir dir;
  const Recorded r = record("truck_udds_hdv_gnss", dir);
  const std::map<std::string, std::vector<double>> truth = truth_columns(dir.file("run/truth.csv"));
  const std::vector<double>& t = truth.at("t_s");
  const std::vector<double>& grade_rad = truth.at("grade_rad");
  const std::vector<double>& distance_m = truth.at("distance_m");
  REQUIRE(t.size() > 1000);
  {
    std::ofstream csv(dir.file("grade.csv"));
    csv << "t_s,grade_pct\n";
    for (std::size_t i = 0; i < t.size(); ++i) csv << fmt::format("{:.17g},{:.17g}\n", t[i], std::tan(grade_rad[i]) * 100.0);
  }
  ReplayOptions o = options_for(r, dir, "j1939_truck", "truck_4x2_19t");
  o.grade_reference_path = dir.file("grade.csv");
  const ReplayResult result = replay_to_directory(o, dir.file("replay"));
  check_same_estimates(dir, dir.file("replay"));  // the same estimates, tick for tick

  const nlohmann::json run = json_of(dir.file("run/metrics.json"));
  const nlohmann::json replayed = json_of(dir.file("replay/metrics.json"));
  CHECK(replayed["grade_reference"] == o.grade_reference_path);
  CHECK(replayed["true_mass_kg"] == run["true_mass_kg"]);
  // The same keys as the run's, metric for metric.
  const nlohmann::json& run_rls = run["estimators"]["rls_mff"];
  const nlohmann::json& replay_rls = replayed["estimators"]["rls_mff"];
  for (const auto& [key, value] : run_rls.items()) CHECK(replay_rls.contains(key));
  CHECK(replay_rls.size() == run_rls.size());
  REQUIRE(run_rls["grade_rms_error_deg"].is_number());
  REQUIRE(replay_rls["grade_rms_error_deg"].is_number());

  // Tolerance. The run scores every tick against the exact truth θ(t) = G(s(t)), G the road's grade,
  // linear in distance s between its breakpoints; the replay scores the same valid estimates (checked
  // above) in the same window from 300 s on, which the reference's rows (first trace row 0.1 s, last
  // the run's end) cover, but ends at the tick of the log's last frame: the run's RMS over the
  // replay's ticks, RMS', is recovered exactly from its traces (run_grade_over_replay_ticks). The
  // replay scores those ticks against L(t), θ linearly interpolated between truth.csv's rows one trace
  // period apart. L(t) lies between θ(t_j) and θ(t_j+1), so
  //   |L(t) − θ(t)| ≤ max over [t_j, t_j+1] of |θ − θ(t_j)| ≤ max|G'| · Δs_j,
  // Δs_j the distance driven over that trace interval (the truck does not reverse: distance never
  // falls between rows, checked), plus truth.csv's rounding (grade to 1e-7 rad, distance to 1e-4 m).
  // With the per-tick error e_i of the run and δ_i = L − θ added in the replay, Minkowski's inequality
  // bounds the difference of the two RMS over the same ticks: |RMS(e + δ) − RMS(e)| ≤ RMS(δ) ≤ max|δ|.
  const RunGrade run_grade = run_grade_over_replay_ticks(dir, r, result.duration_s);
  double max_slope_rad_per_m = 0.0;
  for (std::size_t i = 1; i < r.scenario.road_distance_m.size(); ++i) {
    max_slope_rad_per_m = std::max(max_slope_rad_per_m, std::abs(r.scenario.road_grade_rad[i] - r.scenario.road_grade_rad[i - 1]) /
                                                            (r.scenario.road_distance_m[i] - r.scenario.road_distance_m[i - 1]));
  }
  double max_step_m = 0.0;
  for (std::size_t i = 1; i < distance_m.size(); ++i) {
    REQUIRE(distance_m[i] >= distance_m[i - 1]);
    max_step_m = std::max(max_step_m, distance_m[i] - distance_m[i - 1]);
  }
  const double bound_deg = (max_slope_rad_per_m * (max_step_m + 1e-4) + 0.5e-7) / kDegToRad + run_grade.rounding_deg;
  const double replay_grade = replay_rls["grade_rms_error_deg"];
  INFO("bound " << bound_deg << " deg from max|G'| = " << max_slope_rad_per_m << " rad/m over " << max_step_m << " m; run "
                << run_rls["grade_rms_error_deg"].get<double>() << " deg, over the replay's ticks " << run_grade.rms_deg
                << " deg, replay " << replay_grade << " deg");
  CHECK(std::abs(replay_grade - run_grade.rms_deg) <= bound_deg);
  CHECK(bound_deg < 0.01);  // the bound itself is small against the error scored (tenths of a degree)
}

TEST_CASE("replay: a grade reference over part of the log scores the grade there only", "[replay]") {
  test::TempDir dir;
  const Recorded r = record("truck_udds_hdv", dir);  // on a constant 2 % grade
  ReplayOptions o = options_for(r, dir, "j1939_truck", "truck_4x2_19t");
  // The true grade, 2 %, over 500-700 s only; over the whole scored window (300 s on) as a check.
  o.grade_reference_path = dir.write("part.csv", "t_s,grade_pct\n500,2\n700,2\n");
  replay_to_directory(o, dir.file("part"));
  o.grade_reference_path = dir.write("whole.csv", "t_s,grade_pct\n0,2\n2000,2\n");
  const ReplayResult whole_result = replay_to_directory(o, dir.file("whole"));
  const nlohmann::json part = json_of(dir.file("part/metrics.json"))["estimators"]["rls_mff"];
  const nlohmann::json whole = json_of(dir.file("whole/metrics.json"))["estimators"]["rls_mff"];
  // Exact truth over the whole window: the run's number over the same ticks, to the traces' rounding.
  const RunGrade run_grade = run_grade_over_replay_ticks(dir, r, whole_result.duration_s);
  CHECK(std::abs(whole["grade_rms_error_deg"].get<double>() - run_grade.rms_deg) <= run_grade.rounding_deg + 1e-12);
  // Over part of it: another number, and the mass metrics, which every tick scores, unchanged.
  CHECK(std::abs(part["grade_rms_error_deg"].get<double>() - whole["grade_rms_error_deg"].get<double>()) > 1e-6);
  CHECK(part["rms_mass_error_pct"] == whole["rms_mass_error_pct"]);
  CHECK(part["valid_share"] == whole["valid_share"]);
}

TEST_CASE("replay: a bad grade reference is refused before anything is written", "[replay]") {
  test::TempDir dir;
  const Recorded r = record("truck_udds_hdv", dir);
  ReplayOptions o = options_for(r, dir, "j1939_truck", "truck_4x2_19t");
  o.grade_reference_path = dir.write("grade.csv", "t_s,grade_pct\n0,1\n10,150\n");
  CHECK_THROWS_WITH(replay_to_directory(o, dir.file("replay")), o.grade_reference_path + ":3:4: grade_pct = 150 is outside [-100, 100]");
  CHECK_FALSE(std::filesystem::exists(dir.file("replay")));
  o.grade_reference_path = dir.file("missing.csv");
  CHECK_THROWS_WITH(replay_to_directory(o, dir.file("replay")), Catch::Contains("cannot open the grade reference file"));
  CHECK_FALSE(std::filesystem::exists(dir.file("replay")));
  // a reference scores beside a true mass, never alone
  o.grade_reference_path = dir.write("good.csv", "t_s,grade_pct\n0,2\n");
  o.true_mass_kg.reset();
  CHECK_THROWS_WITH(replay_to_directory(o, dir.file("replay")), Catch::Contains("--true-mass-kg"));
  CHECK(std::count_if(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator(),
                      [](const auto& e) { return e.path().filename().string().find("replay") != std::string::npos; }) == 0);
}

}  // namespace
}  // namespace wb
