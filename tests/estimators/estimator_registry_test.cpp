#include "estimators/estimator_registry.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "core/error.hpp"
#include "core/units.hpp"
#include "estimators/rls_mff.hpp"
#include "tests/estimators/truck_signal_simulator.hpp"

TEST_CASE("estimator registry: catalog lists rls_mff with every option", "[estimator_registry]") {
  const wb::EstimatorInfo* info = wb::find_estimator("rls_mff");
  REQUIRE(info != nullptr);
  CHECK_FALSE(info->summary.empty());
  CHECK(wb::find_estimator("no_such_estimator") == nullptr);
  const std::set<std::string> expected = {
      "lambda_mass",           "lambda_grade",          "initial_mass_kg",
      "initial_grade_deg",     "p0_inv_mass_per_n2",    "p0_grade_term_s4_per_m2",
      "p_min_inv_mass_per_n2", "p_max_inv_mass_per_n2", "p_min_grade_term_s4_per_m2",
      "p_max_grade_term_s4_per_m2", "filter_cutoff_hz", "speed_period_s",
      "min_speed_kmh",         "shift_hold_s",          "settle_s",
      "min_excitation_mps2",   "min_excited_updates"};
  std::set<std::string> keys;
  for (const wb::EstimatorOption& o : info->options) {
    INFO(o.key);
    keys.insert(o.key);
    CHECK(o.min <= o.default_value);
    CHECK(o.default_value <= o.max);
    CHECK_FALSE(o.doc.empty());
  }
  CHECK(keys == expected);
  CHECK(keys.size() == info->options.size());  // no duplicates
  // the catalog defaults are the option struct's defaults
  const wb::RlsMffOptions d;
  for (const wb::EstimatorOption& o : info->options) {
    if (o.key == "lambda_mass") CHECK(o.default_value == d.lambda_mass);
    if (o.key == "lambda_grade") CHECK(o.default_value == d.lambda_grade);
    if (o.key == "p0_inv_mass_per_n2") CHECK(o.default_value == d.p0_inv_mass);
    if (o.key == "p_max_inv_mass_per_n2") CHECK(o.default_value == d.p_max_inv_mass);
    if (o.key == "min_speed_kmh") CHECK(o.default_value == Approx(10.0));
  }
}

TEST_CASE("estimator registry: make_estimator applies defaults and checks keys", "[estimator_registry]") {
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  const wb::SignalSet& signals = wb::test::TruckSignalSimulator::signals();
  auto est = wb::make_estimator("rls_mff", "mff", {}, truck, signals);
  REQUIRE(est);
  CHECK(est->name() == "mff");
  const wb::Estimate e = est->estimate();
  CHECK(e.mass_kg == Approx(0.5 * (7500.0 + 19000.0)));  // initial_mass_kg = 0 → midway
  CHECK(e.grade_rad == Approx(0.0).margin(1e-15));
  CHECK_FALSE(e.valid);

  auto custom = wb::make_estimator("rls_mff", "m2", {{"initial_mass_kg", 15000.0}, {"initial_grade_deg", 2.0}}, truck, signals);
  CHECK(custom->estimate().mass_kg == Approx(15000.0));
  CHECK(custom->estimate().grade_rad == Approx(2.0 * wb::kDegToRad).epsilon(1e-12));
  auto projected = wb::make_estimator("rls_mff", "m3", {{"initial_mass_kg", 100.0}}, truck, signals);
  CHECK(projected->estimate().mass_kg == Approx(0.5 * 7500.0));  // onto the plausible band

  CHECK_THROWS_AS(wb::make_estimator("rls_mff", "x", {{"lambda", 0.99}}, truck, signals), wb::InternalError);
  CHECK_THROWS_AS(wb::make_estimator("rls_mff", "x", {{"lambda_mass", 1.5}}, truck, signals), wb::InternalError);
  CHECK_THROWS_AS(wb::make_estimator("rls_mff", "x", {{"min_excited_updates", 2.5}}, truck, signals), wb::InputError);
  CHECK_THROWS_AS(wb::make_estimator("rls_mff", "x", {{"p0_inv_mass_per_n2", 1e-6}}, truck, signals),
                  wb::InputError);  // p0 above the default p_max
  CHECK_THROWS_AS(wb::make_estimator("kalman", "x", {}, truck, signals), wb::InternalError);
  wb::NominalVehicle broken = truck;
  broken.wheel_radius_m = 0.0;
  CHECK_THROWS_AS(wb::make_estimator("rls_mff", "x", {}, broken, signals), wb::InternalError);
}
