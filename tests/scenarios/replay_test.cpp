// Replay of recorded logs: a log the simulator wrote gives its run's estimates bit for bit, in
// either log format; the map file's mistakes are named where they are.

#include "scenarios/replay.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "can/asc_log.hpp"
#include "can/candump_log.hpp"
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

}  // namespace
}  // namespace wb
