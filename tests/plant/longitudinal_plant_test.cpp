#include "plant/longitudinal_plant.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "core/units.hpp"
#include "tests/support/test_vehicle.hpp"

namespace wb {
namespace {

Controls neutral_coast() {
  Controls c;
  c.clutch_depressed = true;
  c.gear_request = 0;
  return c;
}

Controls full_pedal_in(int gear) {
  Controls c;
  c.clutch_depressed = false;
  c.gear_request = gear;
  c.accelerator_pedal = 1.0;
  return c;
}

// A coast in neutral on a flat road into a steady headwind w (0: still air), in closed form. In
// neutral the engine and gearbox are disconnected: only the wheels' inertia adds to the mass m.
// With the airspeed u = v + w, m·du/dt = −(F0 + c·u²): u(t) = √(F0/c)·tan(φ0 − k·t), k = √(F0·c)/m,
// φ0 = atan(u0·√(c/F0)); and ∫v dt = (m/c)·ln(cos(φ0 − k·t)/cos φ0) − w·t.
struct NeutralCoast {
  NeutralCoast(const VehicleParams& p, double v0_mps, double headwind_mps) : v0(v0_mps), w(headwind_mps) {
    const WheelsParams& wheels = test::wheels_of(p);
    m = p.body.mass_kg + wheels.inertia_kgm2 / (wheels.radius_m * wheels.radius_m);
    f0 = wheels.rolling_resistance_coeff * p.body.mass_kg * kGravity;
    c = 0.5 * p.body.air_density_kgpm3 * p.body.drag_area_m2;
    k = std::sqrt(f0 * c) / m;
    phase0 = std::atan((v0 + w) * std::sqrt(c / f0));
  }
  double speed_mps(double t_s) const { return std::sqrt(f0 / c) * std::tan(phase0 - k * t_s) - w; }
  double distance_m(double t_s) const { return m / c * std::log(std::cos(phase0 - k * t_s) / std::cos(phase0)) - w * t_s; }

  double v0, w, m = 0, f0 = 0, c = 0, k = 0, phase0 = 0;
};

}  // namespace

TEST_CASE("coast-down in neutral on a flat road follows m·dv/dt = -(F0 + c·v²)", "[plant]") {
  const VehicleParams p = test::truck_params();
  const Road road = Road::constant_grade(0.0);
  LongitudinalPlant plant(p, road);
  const NeutralCoast coast(p, 25.0, 0.0);
  plant.reset(0.0, 0.0, coast.v0);
  for (int second = 1; second <= 60; ++second) {
    plant.advance(neutral_coast(), second);
    CAPTURE(second);
    REQUIRE(plant.truth().speed_mps == Approx(coast.speed_mps(second)).epsilon(1e-3));
  }
  CHECK(plant.truth().distance_m == Approx(coast.distance_m(60.0)).epsilon(1e-3));
}

TEST_CASE("coast-down into a steady headwind w follows m·du/dt = -(F0 + c·u²) in the airspeed u = v + w", "[plant]") {
  const VehicleParams p = test::truck_params();
  Wind wind;
  wind.headwind_mps = 6.0;
  const Road road = Road::constant_grade(0.0).with_wind(wind);
  LongitudinalPlant plant(p, road);
  const NeutralCoast coast(p, 25.0, wind.headwind_mps);
  plant.reset(0.0, 0.0, coast.v0);
  for (int second = 1; second <= 60; ++second) {
    plant.advance(neutral_coast(), second);
    CAPTURE(second);
    REQUIRE(plant.truth().speed_mps == Approx(coast.speed_mps(second)).epsilon(1e-3));
  }
}

TEST_CASE("coasting from asphalt onto gravel, the rolling resistance rises by the surface's factor at the boundary", "[plant]") {
  const VehicleParams p = test::truck_params();
  const Surface asphalt = surface_named("asphalt"), gravel = surface_named("gravel");
  const Road road = Road::constant_grade(0.0).with_surfaces({{0.0, asphalt}, {300.0, gravel}});
  LongitudinalPlant plant(p, road);
  const NeutralCoast coast(p, 25.0, 0.0);
  plant.reset(0.0, 0.0, coast.v0);
  // At every tick the deceleration is (f·m·g + c·v²)/m_eff at the speed there, f the coefficient of
  // the surface under the vehicle: f_0 up to 300 m, 1.5·f_0 (Wong's gravel) from there (to rounding).
  int before = 0, after = 0;
  for (int tick = 1; tick <= 2000; ++tick) {
    plant.advance(neutral_coast(), 0.01 * tick);
    const TruthSample t = plant.truth();
    const double factor = t.distance_m < 300.0 ? asphalt.tyre_factor : gravel.tyre_factor;
    (t.distance_m < 300.0 ? before : after) += 1;
    const double expected = -(factor * coast.f0 + coast.c * t.speed_mps * t.speed_mps) / coast.m;
    CAPTURE(t.distance_m);
    REQUIRE(t.accel_mps2 == Approx(expected).epsilon(1e-12));
    // the truth's effective coefficient, what an estimator's C_r stands for: the surface's f on a flat road
    REQUIRE(t.rolling_resistance_coeff == Approx(factor * test::wheels_of(p).rolling_resistance_coeff).epsilon(1e-12));
  }
  CHECK(before > 100);
  CHECK(after > 100);
  CHECK(gravel.tyre_factor == 1.5);
}

TEST_CASE("on a circle the tyres' cornering resistance is (m·v²·κ)²/C_α, and the energy ledger books it", "[plant]") {
  const VehicleParams p = test::truck_params();
  const double radius_m = 150.0, kappa = 1.0 / radius_m;
  const Road road = Road::constant_grade(0.0).with_turns({{0.0, 1e5, radius_m, true}});
  LongitudinalPlant plant(p, road, PlantOptions{0.01, DrivelineModel::kFull, true});
  const NeutralCoast straight(p, 20.0, 0.0);
  const double c_alpha = test::wheels_of(p).cornering_coefficient_per_rad * p.body.mass_kg * kGravity;  // C_α [N/rad]
  plant.reset(0.0, 0.0, straight.v0);
  const double start_j = plant.kinetic_energy_j();
  for (int tick = 1; tick <= 1000; ++tick) {
    plant.advance(neutral_coast(), 0.01 * tick);
    const TruthSample t = plant.truth();
    const double v = t.speed_mps;
    const double lateral_n = p.body.mass_kg * v * v * kappa;  // F_y = m·v²·κ, at a slip angle F_y/C_α
    const double cornering_n = -straight.m * t.accel_mps2 - straight.f0 - straight.c * v * v;
    CAPTURE(v);
    REQUIRE(cornering_n == Approx(lateral_n * lateral_n / c_alpha).epsilon(1e-9));
  }
  // In neutral nothing drives: the kinetic energy went into rolling, drag and cornering.
  const EnergyLedger e = plant.energy();
  CHECK(e.prime_mover_j == 0.0);
  CHECK(e.cornering_j > 0.1 * e.losses_j());
  CHECK(start_j - plant.kinetic_energy_j() == Approx(e.losses_j() - e.discrete_j).epsilon(1e-6));
}

TEST_CASE("a skid-steered track's cornering resistance is M_r·κ, M_r = μ_t·W·l/4", "[plant]") {
  TracksParams k;
  k.sprocket_radius_m = 0.3;
  k.contact_length_m = 4.6;
  const Tracks tracks(k);
  const Surface cement = surface_named("cement"), sand = surface_named("sand");
  const double weight_n = 31000.0 * kGravity, kappa = 1.0 / 40.0;
  // Wong: M_r = μ_t·W·l/4; its power M_r·ω = M_r·v·κ is a force M_r·κ at any speed, either way round.
  for (const double v : {0.5, 10.0}) {
    CHECK(tracks.cornering_coefficient(v, kappa, cement) * weight_n == Approx(0.5 * weight_n * 4.6 / 4.0 * kappa));
    CHECK(tracks.cornering_coefficient(v, -kappa, sand) * weight_n == Approx(0.4 * weight_n * 4.6 / 4.0 * kappa));
  }
  CHECK(tracks.cornering_coefficient(10.0, 0.0, cement) == 0.0);
}

TEST_CASE("a gust is a 1 - cos bump of headwind over its stretch, on top of the steady wind", "[plant]") {
  Wind wind;
  wind.headwind_mps = -2.0;  // a tailwind
  wind.gusts = {{100.0, 50.0, 10.0}};
  CHECK(wind.headwind_at(99.0) == -2.0);
  CHECK(wind.headwind_at(100.0) == -2.0);
  CHECK(wind.headwind_at(112.5) == Approx(-2.0 + 5.0 * (1.0 - std::cos(kPi / 2.0))));
  CHECK(wind.headwind_at(125.0) == Approx(8.0));
  CHECK(wind.headwind_at(150.0) == Approx(-2.0));
  CHECK(Road::constant_grade(0.0).with_wind(wind).headwind_mps(125.0) == Approx(8.0));
  wind.gusts[0].length_m = 0.0;
  CHECK_THROWS_WITH(Road::constant_grade(0.0).with_wind(wind), Catch::Contains("road.gusts[0].length_m"));
}

TEST_CASE("constant tractive force on a constant grade: acceleration from the force balance with reflected inertia",
          "[plant]") {
  VehicleParams p = test::truck_params();
  p.body.drag_area_m2 = 0.0;  // no speed-dependent force: the acceleration is constant
  DieselEngineParams& e = test::engine_of(p);
  e.full_load_torque_nm.assign(e.full_load_torque_nm.size(), 650.0);
  e.friction_torque_nm.assign(e.friction_torque_nm.size(), 50.0);
  p.driveline.gearbox.shift_time_s = 0.0;
  const double grade = std::atan(0.03);
  const Road road = Road::constant_grade(grade);
  LongitudinalPlant plant(p, road);
  const int gear = 3;
  const double ratio = p.driveline.gearbox.ratios[gear - 1] * p.driveline.final_drive_ratio;
  const double eta = p.driveline.gearbox.efficiencies[gear - 1] * p.driveline.final_drive_efficiency;
  const double r = test::wheels_of(p).radius_m;
  // Start where the engine turns at 1500 rpm so the clutch is locked.
  const double v0 = 1500.0 * kRpmToRadPerS / ratio * r;
  plant.reset(0.0, 0.0, v0);

  const double traction = 650.0 * ratio * eta / r;
  const double resistance = p.body.mass_kg * kGravity * (test::wheels_of(p).rolling_resistance_coeff * std::cos(grade) + std::sin(grade));
  const double reflected = ((e.inertia_kgm2 + p.driveline.gearbox.inertia_kgm2) * ratio * ratio + test::wheels_of(p).inertia_kgm2) / (r * r);
  const double expected = (traction - resistance) / (p.body.mass_kg + reflected);
  REQUIRE(expected > 0.1);

  plant.advance(full_pedal_in(gear), 5.0);
  REQUIRE(plant.clutch_state() == ClutchState::kLocked);
  CHECK(plant.truth().accel_mps2 == Approx(expected).epsilon(1e-3));
  CHECK((plant.truth().speed_mps - v0) / 5.0 == Approx(expected).epsilon(1e-3));
  CHECK(plant.truth().engine_speed_radps == Approx(plant.truth().speed_mps * ratio / r).epsilon(1e-9));
}

TEST_CASE("a locked driveline's reflected inertia is ((J_e + J_gb)·R² + J_w)/r², and neutral leaves the wheels only",
          "[plant]") {
  VehicleParams p = test::truck_params();
  p.body.drag_area_m2 = 0.0;
  test::wheels_of(p).rolling_resistance_coeff = 0.0;
  p.driveline.gearbox.shift_time_s = 0.0;
  // With no resistance, only the grade decelerates: a = -m·g·sin θ / M_eff, so M_eff is measured directly.
  const double grade = std::atan(0.02);
  const Road road = Road::constant_grade(grade);
  const double r = test::wheels_of(p).radius_m;
  const int gear = 1;
  const double ratio = p.driveline.gearbox.ratios[0] * p.driveline.final_drive_ratio;
  for (const bool locked : {true, false}) {
    LongitudinalPlant plant(p, road);
    plant.reset(0.0, 0.0, 1800.0 * kRpmToRadPerS / ratio * r);
    Controls c = locked ? full_pedal_in(gear) : neutral_coast();
    c.accelerator_pedal = 0.0;
    plant.advance(c, 0.01);
    const TruthSample s = plant.truth();
    // Locked, the engine motors with its friction torque: it appears at the wheel divided by η.
    const double eta = p.driveline.gearbox.efficiencies[0] * p.driveline.final_drive_efficiency;
    const double drag = locked ? s.engine_friction_torque_nm * ratio / eta / r : 0.0;
    const double m_eff = (-p.body.mass_kg * kGravity * std::sin(grade) - drag) / s.accel_mps2;
    const double rotating = locked ? (test::engine_of(p).inertia_kgm2 + p.driveline.gearbox.inertia_kgm2) * ratio * ratio : 0.0;
    CAPTURE(locked);
    CHECK(m_eff == Approx(p.body.mass_kg + (rotating + test::wheels_of(p).inertia_kgm2) / (r * r)).epsilon(1e-9));
  }
}

TEST_CASE("braking to a stop holds the vehicle and it never rolls backwards", "[plant]") {
  const VehicleParams p = test::truck_params();
  const Road road = Road::constant_grade(std::atan(0.05));
  LongitudinalPlant plant(p, road);
  plant.reset(0.0, 0.0, 5.0);
  Controls c = neutral_coast();
  c.brake_demand = 0.5;
  plant.advance(c, 10.0);
  CHECK(plant.truth().speed_mps == 0.0);
  const double stopped_at = plant.truth().distance_m;
  c.brake_demand = 0.0;  // uphill with no brake: held by the no-rollback rule
  plant.advance(c, 20.0);
  CHECK(plant.truth().speed_mps == 0.0);
  CHECK(plant.truth().distance_m == stopped_at);
}

TEST_CASE("a launch slips the clutch at launch speed and then locks", "[plant]") {
  VehicleParams p = test::truck_params();
  p.driveline.gearbox.shift_time_s = 0.0;
  const Road road = Road::constant_grade(0.0);
  LongitudinalPlant plant(p, road);
  Controls c = full_pedal_in(1);
  c.accelerator_pedal = 0.5;
  plant.advance(c, 0.5);
  REQUIRE(plant.clutch_state() == ClutchState::kSlipping);
  CHECK(plant.truth().engine_speed_radps == Approx(p.driveline.clutch->launch_speed_radps));
  CHECK(plant.truth().clutch_depressed);
  plant.advance(c, 20.0);
  CHECK(plant.clutch_state() == ClutchState::kLocked);
  CHECK_FALSE(plant.truth().clutch_depressed);
  CHECK(plant.truth().engine_speed_radps > p.driveline.clutch->launch_speed_radps);
}

TEST_CASE("a shift interrupts the torque for the shift time", "[plant]") {
  const VehicleParams p = test::truck_params();  // shift time 1 s
  const Road road = Road::constant_grade(0.0);
  LongitudinalPlant plant(p, road);
  const double ratio2 = p.driveline.gearbox.ratios[1] * p.driveline.final_drive_ratio;
  plant.reset(0.0, 0.0, 1500.0 * kRpmToRadPerS / ratio2 * test::wheels_of(p).radius_m);
  plant.advance(full_pedal_in(2), 0.5);
  CHECK(plant.truth().gear == 0);
  CHECK(plant.truth().accel_mps2 < 0.0);  // rolling and drag only
  plant.advance(full_pedal_in(2), 1.2);
  CHECK(plant.truth().gear == 2);
  CHECK(plant.truth().accel_mps2 > 0.0);
}

TEST_CASE("a pedal that jumps at every tick is integrated as accurately as a steady one", "[plant]") {
  // The inputs jump at tick boundaries; a one-step method started afresh at every tick takes each
  // jump exactly. Against the same plant at 1/100 of the step, after 60 s of a pedal alternating
  // 0.2/0.8 every tick in 4th gear: the speed agrees to 1e-7 m/s, the tolerance the foundation's
  // CVODE was set to (and missed by 100× after a step of the pedal).
  const VehicleParams p = test::truck_params();
  const Road road = Road::constant_grade(0.01);
  PlantOptions fine;
  fine.max_step_s = 1e-4;
  LongitudinalPlant coarse_plant(p, road), fine_plant(p, road, fine);
  const double v0 = 1400.0 * kRpmToRadPerS / (p.driveline.gearbox.ratios[3] * p.driveline.final_drive_ratio) * test::wheels_of(p).radius_m;
  coarse_plant.reset(0.0, 0.0, v0);
  fine_plant.reset(0.0, 0.0, v0);
  Controls c = full_pedal_in(4);
  double max_difference = 0.0;
  for (int k = 1; k <= 6000; ++k) {
    c.accelerator_pedal = k % 2 == 0 ? 0.2 : 0.8;
    coarse_plant.advance(c, 0.01 * k);
    fine_plant.advance(c, 0.01 * k);
    max_difference = std::max(max_difference, std::abs(coarse_plant.truth().speed_mps - fine_plant.truth().speed_mps));
  }
  REQUIRE(coarse_plant.clutch_state() == ClutchState::kLocked);
  CAPTURE(max_difference);
  CHECK(max_difference > 0.0);  // the two integrations are independent, not the same computation
  CHECK(max_difference < 1e-7);
}

TEST_CASE("invalid vehicle parameters are rejected with the parameter's name", "[plant]") {
  VehicleParams p = test::truck_params();
  test::wheels_of(p).radius_m = std::nan("");
  const Road road = Road::constant_grade(0.0);
  CHECK_THROWS_WITH(LongitudinalPlant(p, road), Catch::Contains("wheels.radius_m"));
  p = test::truck_params();
  p.driveline.gearbox.efficiencies.pop_back();
  CHECK_THROWS_AS(LongitudinalPlant(p, road), InputError);
}

}  // namespace wb
