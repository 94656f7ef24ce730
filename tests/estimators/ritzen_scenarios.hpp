#pragma once
/// @file
/// Test helpers for ritzen_shift and ritzen_accel on the real plant: scenario files written in the
/// test (the shipped vehicles, a drive cycle of the library) and one closed-loop run whose
/// estimator, of type E, is observed after each of its updates; and a shift ladder on the
/// synthetic bus of truck_signal_simulator.hpp.

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "scenarios/closed_loop_runner.hpp"
#include "scenarios/scenario_loader.hpp"
#include "tests/estimators/truck_signal_simulator.hpp"
#include "tests/support/temp_dir.hpp"

namespace wb::test {

/// What one scenario of these tests sets.
struct RitzenScenario {
  std::string vehicle = "vehicles/truck_4x2_19t.toml";  ///< a library path, or an absolute one
  std::string cycle = "cycles/cbd_bus.csv";             ///< a library path
  double payload_kg = 11000.0;
  double grade_pct = 1.0;
  std::string road;                                     ///< the [road] lines instead of grade_pct
  double duration_s = 0.0;                              ///< 0: the cycle's
  std::string truth;                                    ///< extra [truth] lines
  std::string sensors = "preset = \"ideal\"";           ///< the [sensors] lines
  std::string estimator = "type = \"ritzen_shift\"";    ///< the [[estimator]] lines
  long seed = 1;
  std::string extra;                                    ///< more tables, e.g. [[payload_events]]
};

/// The scenario file's text.
inline std::string scenario_text(const RitzenScenario& s) {
  const auto lib = [](const std::string& p) { return p.empty() || p[0] == '/' ? p : library_dir() + "/" + p; };
  std::ostringstream o;
  o << "[scenario]\nname = \"ritzen_test\"\nvehicle = \"" << lib(s.vehicle) << "\"\ntick_s = 0.01\nseed = " << s.seed << "\n";
  if (s.duration_s > 0.0) o << "duration_s = " << s.duration_s << "\n";
  o << "\n[truth]\npayload_kg = " << s.payload_kg << "\n" << s.truth << "\n";
  o << "\n[road]\n";
  if (s.road.empty()) {
    o << "grade_pct = " << s.grade_pct << "\n";
  } else {
    o << s.road << "\n";
  }
  o << "\n[driver]\ncycle = \"" << lib(s.cycle) << "\"\n";
  o << "\n[sensors]\n" << s.sensors << "\n";
  o << "\n[[estimator]]\n" << s.estimator << "\n";
  o << "\n" << s.extra << "\n";
  return o.str();
}

/// The tractor of tractor_6x2_trailer.toml without its semi-trailer, as a rigid vehicle of the same
/// driveline: the [vehicle.trailer] tables cut out, the unladen mass less the trailer's 7.5 t, the
/// trailer's brakes (140 kN) added to the tractor's so that it stops as the combination does.
/// Written into `dir`; returns its path.
inline std::string solo_tractor(const TempDir& dir) {
  std::ifstream in(library_dir() + "/vehicles/tractor_6x2_trailer.toml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  };
  const std::size_t from = text.find("[vehicle.trailer]");
  const std::size_t to = text.find("[vehicle.accessories]");
  REQUIRE(from != std::string::npos);
  REQUIRE(to != std::string::npos);
  REQUIRE(from < to);
  text.erase(from, to - from);
  replace("unladen_mass_kg = 16000", "unladen_mass_kg = 8500");
  replace("max_brake_force_n = 75000", "max_brake_force_n = 215000");
  return dir.write("tractor_solo.toml", text);
}

/// The text of the shipped scenario `name` (scenarios/library/NAME.toml) with its relative paths
/// made absolute, so that it can be edited and written anywhere.
inline std::string shipped_text(const std::string& name) {
  std::ifstream in(library_dir() + "/" + name + ".toml");
  REQUIRE(in.good());
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  for (const char* key : {"vehicle = \"", "cycle = \""}) {
    const std::size_t at = text.find(key);
    if (at != std::string::npos) text.insert(at + std::string(key).size(), library_dir() + "/");
  }
  return text;
}

/// `text` with its first `from` replaced by `to` (which must be there).
inline std::string edited(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

/// One closed-loop run of the scenario file `text`; `observe` sees the estimator (cast to E) after
/// each of its updates.
template <class E>
RunResult run_ritzen_text(const std::string& text, const std::function<void(const E&)>& observe) {
  const TempDir dir;
  const ScenarioSpec scenario = load_scenario(dir.write("scenario.toml", text));
  RunSinks sinks;
  sinks.after_update = [&](std::size_t, const Estimator& estimator, const SignalSnapshot&) {
    observe(dynamic_cast<const E&>(estimator));
  };
  RunResult result = run_closed_loop(scenario, sinks);
  REQUIRE(result.ok);
  return result;
}

/// One closed-loop run of `s`; `observe` sees the estimator (cast to E) after each of its updates.
template <class E>
RunResult run_ritzen(const RitzenScenario& s, const std::function<void(const E&)>& observe) {
  return run_ritzen_text<E>(scenario_text(s), observe);
}

// ---- a synthetic bus: the estimator's own model, exactly (truck_signal_simulator.hpp) ----

inline constexpr double kMass = 19000.0;  // the synthetic truck's true mass [kg]

/// A shift ladder of 24.4 s on a 1 % grade, repeated: 4 s each in gears 2, 3, 4 and 5 at 602 N·m
/// (0.86·T_ref, so SPN 513 carries it without rounding), 0.8 s of neutral between them (torque
/// interrupted), then 6 s braking at 1 m/s² in 5th with no torque, which takes off about what the
/// cycle gained (8 m/s at the start, −0.1 m/s a cycle). Three shift events a cycle.
inline constexpr double kLadderS = 24.4;
inline int ladder_gear(double t) {
  const double tau = std::fmod(t, kLadderS);
  const double starts[] = {0.0, 4.8, 9.6, 14.4};
  for (int i = 3; i >= 0; --i) {
    if (tau >= starts[i]) return tau < starts[i] + 4.0 || i == 3 ? 2 + i : 0;
  }
  return 2;
}
inline bool ladder_braking(double t) { return std::fmod(t, kLadderS) >= 18.4; }

inline TruckScript ladder_script(double torque_nm = 602.0) {
  TruckScript s;
  s.mass_kg = kMass;
  s.grade_rad = std::atan(0.01);
  s.initial_speed_mps = 8.0;
  s.net_torque_nm = [torque_nm](double t) { return ladder_braking(t) || ladder_gear(t) == 0 ? 0.0 : torque_nm; };
  s.gear = [](double t) { return ladder_gear(t); };
  s.brake_force_n = [](double t) { return ladder_braking(t) ? 1.0 * kMass : 0.0; };
  return s;
}

/// Runs `est` on `sim` for duration_s at the 10 ms tick; `check` sees every estimate.
inline void run(Estimator& est, TruckSignalSimulator& sim, SignalSnapshot& bus, double duration_s,
                const std::function<void(const Estimate&)>& check = [](const Estimate&) {}) {
  for (std::int64_t k = 10; k <= static_cast<std::int64_t>(std::lround(duration_s * 1000.0)); k += 10) {
    sim.advance_to(k, bus);
    est.update(static_cast<double>(k) * 1e-3, bus);
    check(est.estimate());
  }
}

/// Never NaN-valid, never infinite.
inline void check_sane(const Estimate& e) {
  REQUIRE_FALSE(std::isinf(e.mass_kg.value));
  REQUIRE_FALSE(std::isinf(e.grade_rad.value));
  if (e.mass_kg.valid) REQUIRE(std::isfinite(e.mass_kg.value));
  if (e.grade_rad.valid) REQUIRE(std::isfinite(e.grade_rad.value));
}

/// Root-mean-square deviation of `x` from `about`.
inline double stddev(const std::vector<double>& x, double about) {
  double s = 0.0;
  for (const double v : x) s += (v - about) * (v - about);
  return std::sqrt(s / static_cast<double>(x.size()));
}

}  // namespace wb::test
