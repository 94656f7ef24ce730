// gabp_torque: f by RLS on the torque of the GA–BP network ([Jia 2023]; estimators/gabp_torque.hpp),
// on closed-loop runs of the real tracked plant (scenario TOML written here).

#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <string>

#include "can/message_catalog.hpp"
#include "core/error.hpp"
#include "estimators/estimator_registry.hpp"
#include "estimators/gabp_torque.hpp"
#include "scenarios/closed_loop_runner.hpp"
#include "scenarios/scenario.hpp"
#include "scenarios/scenario_loader.hpp"
#include "tests/support/temp_dir.hpp"

namespace wb {
namespace {

/// tracked_31t on a level straight cement road (f = 0.045), accessories and the tracks' speed term
/// off in the truth; the driver holds 25 km/h (4th gear) with throttle pulses of +0.2 m/s² for 3 s
/// every 10 s (inside a_th = 0.4 m/s²), so the network sees a spread of pedal and engine speed.
struct GabpRun {
  RunResult result;
  GabpTorqueDiagnostics diagnostics;
  double coeff = std::nan("");
  bool valid = false;
  double screening_coeff = std::nan("");  // rls_f's own f̂ inside, from the bus's torque
};

GabpRun run_gabp(const std::string& preset, const std::string& estimator_lines, const std::string& extra = "",
                 const std::string& road = "grade_pct = 0.0\nsurface = \"cement\"\n", int duration_s = 300) {
  test::TempDir dir;
  dir.write("cycle.csv", "t_s,speed_kmh\n0,0\n2,0\n40,25\n" + std::to_string(duration_s) + ",25\n");
  const std::string path = dir.write("scenario.toml", R"([scenario]
name = "gabp_torque_cement"
vehicle = ")" + test::library_dir() + R"(/vehicles/tracked_31t.toml"
tick_s = 0.01
seed = 1

[road]
)" + road + R"(
[driver]
cycle = "cycle.csv"
pulse_period_s = 10
pulse_duration_s = 3
pulse_accel_mps2 = 0.2

[sensors]
preset = ")" + preset + R"("

[truth]
accessory_scale = 0
rolling_resistance_per_kmh = 0

[metrics]
score_after_s = 60
)" + extra + R"(
[[estimator]]
type = "gabp_torque"
)" + estimator_lines);
  const ScenarioSpec scenario = load_scenario(path);
  GabpRun run;
  RunSinks sinks;
  sinks.after_update = [&](std::size_t, const Estimator& estimator, const SignalSnapshot&) {
    const auto& g = dynamic_cast<const GabpTorque&>(estimator);
    run.diagnostics = g.diagnostics();
    run.coeff = g.estimate().rolling_resistance_coeff.value;
    run.valid = g.estimate().rolling_resistance_coeff.valid;
    run.screening_coeff = g.screening().estimate().rolling_resistance_coeff.value;
  };
  run.result = run_closed_loop(scenario, sinks);
  return run;
}

// In 4th gear one N·m of engine torque is Δf = i_4·η_4/(r·m·g) = 6.71·0.75/(0.283·31000·9.80665).
constexpr double kCoeffPerNm = 5.85e-5;

}  // namespace

TEST_CASE("GabpTorque: registry entry and a bus without what it needs", "[gabp_torque]") {
  const EstimatorInfo* info = find_estimator("gabp_torque");
  REQUIRE(info != nullptr);
  const EstimatorParameters d = EstimatorParameters::defaults(info->parameters);
  // [Jia 2023] §4 and §2.
  CHECK(d.integer("hidden") == 10);
  CHECK(d.integer("ga_generations") == 30);
  CHECK(d.integer("ga_population") == 5);
  CHECK(d.number("ga_crossover") == 0.7);
  CHECK(d.number("ga_mutation") == 0.1);
  CHECK(d.number("lambda") == 0.98);
  const NominalVehicle vehicle = nominal_vehicle(load_vehicle(test::library_dir() + "/vehicles/tracked_31t.toml"));
  SignalSet no_pedal;
  no_pedal.add(bus_signal::kWheelSpeed);
  no_pedal.add(bus_signal::kActualEngineTorque);
  no_pedal.add(bus_signal::kCurrentGear);
  no_pedal.add(bus_signal::kEngineSpeed);
  CHECK_THROWS_WITH(make_estimator("gabp_torque", "g", d, vehicle, no_pedal), Catch::Contains("accelerator_pedal"));
  const std::unique_ptr<Estimator> e =
      make_estimator("gabp_torque", "g", d, vehicle, message_catalog("j1939_truck").signals());
  CHECK_FALSE(e->estimate().rolling_resistance_coeff.valid);
  CHECK(std::isnan(e->estimate().mass_kg.value));
}

TEST_CASE("GabpTorque: trained on its own labels, the real plant, noise-free", "[gabp_torque]") {
  const GabpRun run = run_gabp("ideal", "");
  REQUIRE(run.result.ok);
  const GabpTorqueDiagnostics& d = run.diagnostics;
  const EstimatorMetrics& m = run.result.metrics.at(0);
  INFO("training R² " << d.training_r2 << ", RMSE " << d.training_rmse_nm << " N·m, GA error " << d.ga_error
       << ", BP error " << d.bp_error << ", updates " << d.updates << "; final f error "
       << m.final_rolling_resistance_error << ", last torque " << d.last_torque_nm << " (bus "
       << d.last_bus_torque_nm << ")");
  REQUIRE(d.trained);
  CHECK(run.valid);
  CHECK(d.training_r2 > 0.9);  // [Jia 2023] C1: R ≈ 0.91 on their data
  // The labels are eq. 1 with the nominal f (0.045, the cement's), so f̂ is that f plus the network's
  // error at the operating point, a bias of at most about its training RMSE: Δf ≤ k·σ_e (4th gear),
  // doubled for the pulses' share of the training set (the held speed dominates the later updates).
  CHECK(m.final_rolling_resistance_error == Approx(0.0).margin(2.0 * kCoeffPerNm * d.training_rmse_nm));
}

TEST_CASE("GabpTorque: the labels' f is what comes back (the seed's circular validation)", "[gabp_torque]") {
  // The extraction's §6.2.1: the network is trained on torques made from eq. 1 with an assumed f,
  // and f̂ comes from the same equation, so on the same road f̂ returns the assumed f, not the road's.
  // Labelled with sand's 0.06 on cement (0.045): f̂ ≈ 0.06.
  const GabpRun run = run_gabp("ideal", "label_coeff = 0.06\n");
  REQUIRE(run.result.ok);
  const GabpTorqueDiagnostics& d = run.diagnostics;
  INFO("f " << run.coeff << ", training RMSE " << d.training_rmse_nm << " N·m");
  REQUIRE(run.valid);
  // On sand's labels the torque is 1026 instead of 774 N·m at the same speed: the network learnt
  // the larger torque, the same bound as above.
  CHECK(run.coeff == Approx(0.06).margin(2.0 * kCoeffPerNm * d.training_rmse_nm));
  CHECK(std::abs(run.coeff - 0.045) > 0.01);
}

TEST_CASE("GabpTorque: production sensors", "[gabp_torque]") {
  // The labels carry the filter's acceleration noise: σ_â ≈ 0.04 m/s² with the production wheel
  // speed (speed_fusion_filter.hpp) is σ_T = (m + m_rot(4))·σ_â·r/(i_4·η_4) = 34 480·0.04·0.0562 ≈
  // 78 N·m per label, and the rates n'_e, β' are differences of noisy means: the network's residual
  // grows (measured: RMSE 133 N·m, R 0.48, against 36 N·m and 0.96 noise-free). Its error at the
  // operating point is of the order of that residual: the bound of the noise-free test, 2·k·σ_e.
  // (Measured: f error −5.9e-3 against a bound of 15.6e-3.)
  const GabpRun run = run_gabp("production", "");
  REQUIRE(run.result.ok);
  const GabpTorqueDiagnostics& d = run.diagnostics;
  const EstimatorMetrics& m = run.result.metrics.at(0);
  INFO("training R² " << d.training_r2 << ", RMSE " << d.training_rmse_nm << " N·m; final f error "
       << m.final_rolling_resistance_error << ", last torque " << d.last_torque_nm << " (bus " << d.last_bus_torque_nm << ")");
  REQUIRE(d.trained);
  CHECK(run.valid);
  CHECK(m.final_rolling_resistance_error == Approx(0.0).margin(2.0 * kCoeffPerNm * d.training_rmse_nm));
}

TEST_CASE("GabpTorque: a silent engine ECU and production sensors give no NaN", "[gabp_torque]") {
  // EEC1 (torque and engine speed) and EEC2 (pedal) stop for 20 s mid-run: no features, no
  // screened samples, the estimate held.
  const GabpRun run = run_gabp("production", "", R"(
[[bus.faults]]
kind = "silent_node"
node = "Engine"
start_s = 200
end_s = 220
)");
  REQUIRE(run.result.ok);
  INFO("f " << run.coeff << ", updates " << run.diagnostics.updates);
  CHECK(std::isfinite(run.coeff));
  CHECK(run.diagnostics.trained);
  CHECK(run.valid);
}

TEST_CASE("GabpTorque: trained on cement, the network does not see sand", "[gabp_torque]") {
  // The extraction's harness test 1 (§6.3): train on one road, estimate on another. The first
  // 1200 m are cement (the training set fills there), then sand (f = 0.06) for 200 s. The torque the
  // network predicts on sand stays near the cement's (it was never shown that load at a held speed),
  // so f̂ stays near 0.045, while rls_f inside, on the bus's torque, follows the sand.
  // Measured (seed 1): f̂ 0.0445, T̂_e 743 N·m against the bus's 1035 N·m; rls_f 0.060.
  const GabpRun run = run_gabp("ideal", "", "",
                               "grade_pct = 0.0\n\n[[road.surfaces]]\nfrom_m = 0\nsurface = \"cement\"\n\n"
                               "[[road.surfaces]]\nfrom_m = 1200\nsurface = \"sand\"\n",
                               420);
  REQUIRE(run.result.ok);
  const GabpTorqueDiagnostics& d = run.diagnostics;
  INFO("f " << run.coeff << ", rls_f's " << run.screening_coeff << "; torque " << d.last_torque_nm << " N·m, bus "
       << d.last_bus_torque_nm << " N·m");
  REQUIRE(d.trained);
  CHECK(run.screening_coeff == Approx(0.06).margin(1.4e-3));  // rls_f's quantisation bound (rls_f_test.cpp)
  CHECK(std::abs(run.coeff - 0.06) > 0.01);
  CHECK(std::abs(d.last_torque_nm - d.last_bus_torque_nm) > 200.0);
}

TEST_CASE("GabpTorque: NaN frames, standstill and constant signals give no NaN", "[gabp_torque]") {
  const NominalVehicle vehicle = nominal_vehicle(load_vehicle(test::library_dir() + "/vehicles/tracked_31t.toml"));
  const SignalSet& signals = message_catalog("j1939_truck").signals();
  const auto feed = [&](GabpTorque& g, double value_of_all) {
    SignalSnapshot s(signals.size());
    for (int k = 1; k <= 600; ++k) {  // 60 s at 10 Hz, every signal each time
      for (std::size_t i = 0; i < signals.size(); ++i) {
        s.set(i, value_of_all, 0.1 * k);
        g.update(0.1 * k, s);
      }
    }
  };
  for (const double value : {std::nan(""), 0.0, 1.0}) {
    INFO("every signal at " << value);
    GabpTorque g("g", vehicle, signals, GabpTorqueOptions{});
    feed(g, value);
    const Estimate e = g.estimate();
    CHECK(std::isfinite(e.rolling_resistance_coeff.value));
    CHECK_FALSE(e.rolling_resistance_coeff.valid);  // never trained on such data
    CHECK_FALSE(g.diagnostics().trained);
  }
}

}  // namespace wb
