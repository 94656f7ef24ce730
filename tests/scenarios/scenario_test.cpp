#include "scenarios/scenario.hpp"

#include <catch2/catch.hpp>

#include "scenarios/closed_loop_runner.hpp"
#include "scenarios/scenario_loader.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/test_vehicle.hpp"

namespace wb {
namespace {

ScenarioSpec demo_base() { return load_scenario(test::library_dir() + "/truck_udds_hdv.toml"); }

}  // namespace

TEST_CASE("the unit tests' truck is the shipped vehicle file at rated payload", "[scenarios]") {
  const VehicleParams file = true_vehicle(demo_base());  // payload 11000 kg, no deviation
  const VehicleParams code = test::truck_params();
  CHECK(file.body.mass_kg == code.body.mass_kg);
  CHECK(file.body.rolling_resistance_coeff == code.body.rolling_resistance_coeff);
  CHECK(file.body.drag_area_m2 == code.body.drag_area_m2);
  CHECK(file.body.wheel_radius_m == code.body.wheel_radius_m);
  CHECK(file.body.wheel_inertia_kgm2 == code.body.wheel_inertia_kgm2);
  CHECK(file.body.max_brake_force_n == code.body.max_brake_force_n);
  const EngineParams& fe = file.driveline.engine;
  const EngineParams& ce = code.driveline.engine;
  REQUIRE(fe.speed_radps.size() == ce.speed_radps.size());
  for (std::size_t i = 0; i < fe.speed_radps.size(); ++i) CHECK(fe.speed_radps[i] == Approx(ce.speed_radps[i]));
  CHECK(fe.full_load_torque_nm == ce.full_load_torque_nm);
  CHECK(fe.friction_torque_nm == ce.friction_torque_nm);
  CHECK(fe.inertia_kgm2 == ce.inertia_kgm2);
  CHECK(file.driveline.gearbox.ratios == code.driveline.gearbox.ratios);
  CHECK(file.driveline.gearbox.efficiencies == code.driveline.gearbox.efficiencies);
  CHECK(file.driveline.final_drive_ratio == code.driveline.final_drive_ratio);
  CHECK(file.driveline.final_drive_efficiency == code.driveline.final_drive_efficiency);
  const NominalVehicle nominal = nominal_vehicle(demo_base().vehicle);
  CHECK(nominal.unladen_mass_kg == test::truck_nominal().unladen_mass_kg);
  CHECK(nominal.max_mass_kg == test::truck_nominal().max_mass_kg);
}

TEST_CASE("the truth departs from the nominal as the scenario says, the estimators' vehicle does not",
          "[scenarios]") {
  ScenarioSpec s = demo_base();
  s.truth.payload_kg = 4000.0;
  s.truth.rolling_resistance_scale = 1.3;
  s.truth.drag_area_scale = 0.9;
  s.truth.driveline_efficiency_scale = 1.02;
  s.truth.accessory_torque_nm = 30.0;
  const VehicleParams truth = true_vehicle(s);
  const VehicleModel& v = s.vehicle;
  CHECK(truth.body.mass_kg == v.unladen_mass_kg + 4000.0);
  CHECK(truth.body.rolling_resistance_coeff == Approx(1.3 * v.body.rolling_resistance_coeff));
  CHECK(truth.body.drag_area_m2 == Approx(0.9 * v.body.drag_area_m2));
  CHECK(truth.driveline.final_drive_efficiency == Approx(1.02 * v.driveline.final_drive_efficiency));
  CHECK(truth.driveline.accessory_torque_nm == Approx(v.driveline.accessory_torque_nm + 30.0));

  const NominalVehicle nominal = nominal_vehicle(v);  // what every estimator is built from
  CHECK(nominal.rolling_resistance_coeff == v.body.rolling_resistance_coeff);
  CHECK(nominal.drag_area_m2 == v.body.drag_area_m2);
  CHECK(nominal.final_drive_efficiency == v.driveline.final_drive_efficiency);
  CHECK(nominal.unladen_mass_kg == v.unladen_mass_kg);
  CHECK(nominal.reference_torque_nm == v.driveline.engine.reference_torque_nm);
  CHECK(nominal.gear_ratios == v.driveline.gearbox.ratios);
}

TEST_CASE("an unmodelled accessory load reaches the estimator as a grade error", "[scenarios]") {
  // A hidden accessory torque lowers the true tractive force by T_acc·R·η/r (about 315 N in top
  // gear for 40 N·m, i.e. 0.1° of grade for 18.5 t), which the fast grade term of rls_mff absorbs.
  // Both runs are noise-free, so the difference is the mismatch alone.
  ScenarioSpec s = demo_base();
  s.sensors.wheel_speed_sigma_mps = 0.0;
  s.sensors.engine_speed_sigma_radps = 0.0;
  s.sensors.actual_torque_sigma = 0.0;
  s.metrics.score_after_s = 300.0;
  const RunResult matched = run_closed_loop(s);
  s.truth.accessory_torque_nm = 40.0;
  const RunResult mismatched = run_closed_loop(s);
  REQUIRE(matched.ok);
  REQUIRE(mismatched.ok);
  CHECK(std::abs(matched.metrics[0].final_mass_error_pct) < 0.5);
  CHECK(mismatched.metrics[0].grade_rms_error_deg > matched.metrics[0].grade_rms_error_deg + 0.05);
}

}  // namespace wb
