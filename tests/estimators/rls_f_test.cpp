// rls_f: the rolling-resistance coefficient of the tracked vehicle by RLS on screened stretches
// ([Jia 2023]; estimators/rls_f.hpp). Two halves: a synthetic bus fed frame by frame (the screening
// rules, the RLS's memory, bad data: fast and exact), and closed-loop runs of the real plant
// (scenario TOML written here, tracked_31t on cement).

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "can/message_catalog.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "estimators/estimator_registry.hpp"
#include "estimators/rls_f.hpp"
#include "scenarios/closed_loop_runner.hpp"
#include "scenarios/scenario.hpp"
#include "scenarios/scenario_loader.hpp"
#include "tests/support/temp_dir.hpp"

namespace wb {
namespace {

constexpr double kSpeedPeriodS = 0.1;   // CCVS1 [s]
constexpr double kTorquePeriodS = 0.02; // EEC1 [s]
constexpr double kFrictionNm = 150.0;   // the engine's friction the synthetic bus reports [N·m]

/// The nominal tracked_31t, as a scenario builds it.
NominalVehicle tracked_nominal() {
  return nominal_vehicle(load_vehicle(test::library_dir() + "/vehicles/tracked_31t.toml"));
}

/// A synthetic J1939 bus of the tracked vehicle driving at a given f, speed and acceleration: every
/// 0.1 s five EEC1 frames, EEC3, ETC2, ETC1 (driveline engaged), then CCVS1; the torque is what eq. 1 needs for f exactly.
class SyntheticBus {
 public:
  explicit SyntheticBus(const std::string& catalog = "j1939_truck")
      : vehicle_(tracked_nominal()), signals_(message_catalog(catalog).signals()), snapshot_(signals_.size()) {}

  const NominalVehicle& vehicle() const { return vehicle_; }
  const SignalSet& signals() const { return signals_; }
  double t_s() const { return t_s_; }
  double speed_mps() const { return v_; }

  // What the next intervals carry (defaults: driving in 4th, clutch up, brake off).
  double f = 0.06;
  double accel_mps2 = 0.0;
  int gear = 4;
  double clutch = 0.0;
  double brake = 0.0;
  bool nan_speed = false;
  bool nan_torque = false;

  /// Starts at speed v.
  void start(double v_mps) { v_ = v_mps; }

  /// Drives for duration_s, updating `estimator` after every frame.
  void drive(Estimator& estimator, double duration_s) {
    const auto steps = static_cast<long>(std::llround(duration_s / kSpeedPeriodS));
    for (long k = 0; k < steps; ++k) interval(estimator);
  }

  /// Sets a signal (if the bus carries it) and updates the estimator.
  void send(Estimator& estimator, SignalName name, double value) {
    const std::size_t i = signals_.find(name);
    if (i == SignalSet::kAbsent) return;
    snapshot_.set(i, value, t_s_);
    estimator.update(t_s_, snapshot_);
  }

 private:
  void interval(Estimator& e) {
    const double v0 = v_;
    const double v1 = std::max(0.0, v0 + accel_mps2 * kSpeedPeriodS);
    // The torque of eq. 1 over the interval: m·g·f + aero (interval mean of v²) + (m + m_rot)·a.
    const double m = vehicle_.unladen_mass_kg;
    const double aero = 0.5 * vehicle_.air_density_kgpm3 * vehicle_.drag_area_m2 * (v0 * v0 + v0 * v1 + v1 * v1) / 3.0;
    const double inertia = gear > 0 ? (m + vehicle_.reflected_mass_kg(gear)) * (v1 - v0) / kSpeedPeriodS : 0.0;
    const double force = m * kGravity * f + aero + inertia;
    const double torque =
        gear > 0 ? force * vehicle_.wheel_radius_m / (vehicle_.overall_ratio(gear) * vehicle_.driveline_efficiency(gear)) : 0.0;
    const double t_ref = vehicle_.reference_torque_nm;
    for (int j = 0; j < 5; ++j) {
      t_s_ += kTorquePeriodS;
      send(e, bus_signal::kActualEngineTorque, nan_torque ? std::nan("") : (torque + kFrictionNm) / t_ref);
    }
    send(e, bus_signal::kNominalFrictionTorque, kFrictionNm / t_ref);
    send(e, bus_signal::kCurrentGear, static_cast<double>(gear));
    send(e, bus_signal::kDrivelineEngaged, gear > 0 && clutch == 0.0 ? 1.0 : 0.0);
    const std::size_t brake_i = signals_.find(bus_signal::kBrakeSwitch);
    const std::size_t clutch_i = signals_.find(bus_signal::kClutchSwitch);
    if (brake_i != SignalSet::kAbsent) snapshot_.set(brake_i, brake, t_s_);
    if (clutch_i != SignalSet::kAbsent) snapshot_.set(clutch_i, clutch, t_s_);
    v_ = v1;
    send(e, bus_signal::kWheelSpeed, nan_speed ? std::nan("") : v1);
  }

  NominalVehicle vehicle_;
  const SignalSet& signals_;
  SignalSnapshot snapshot_;
  double t_s_ = 0.0;
  double v_ = 0.0;
};

RlsF make_rls_f(const SyntheticBus& bus, RlsFOptions options = {}) {
  return RlsF("rls_f", bus.vehicle(), bus.signals(), options);
}

bool finite(const Estimate& e) {
  const EstimatedQuantity& f = e.rolling_resistance_coeff;
  return std::isfinite(f.value) && f.value >= 0.0;
}

}  // namespace

TEST_CASE("RlsF: registry entry, construction and defaults", "[rls_f]") {
  const EstimatorInfo* info = find_estimator("rls_f");
  REQUIRE(info != nullptr);
  const EstimatorParameters d = EstimatorParameters::defaults(info->parameters);
  // The seed's values ([Jia 2023] §2, §3).
  CHECK(d.number("lambda") == 0.98);
  CHECK(d.number("max_pitch_deg") == Approx(3.0));
  CHECK(d.number("max_accel_mps2") == 0.4);
  CHECK(d.number("settle_s") == 10.0);
  CHECK(d.number("max_heading_change_deg") == Approx(5.0));
  CHECK(d.number("kf_q_accel_m2ps4") == 0.5);
  CHECK(d.number("kf_r_speed_m2ps2") == 0.2);
  CHECK(d.number("kf_p0") == 0.1);
  REQUIRE(info->needs.size() == 3);

  SyntheticBus bus;
  const std::unique_ptr<Estimator> built = make_estimator("rls_f", "f", d, bus.vehicle(), bus.signals());
  const Estimate e = built->estimate();
  CHECK(e.rolling_resistance_coeff.value == Approx(0.045));  // the nominal coefficient, not yet valid
  CHECK_FALSE(e.rolling_resistance_coeff.valid);
  CHECK(std::isnan(e.mass_kg.value));  // the method takes the mass as known: not estimated
  CHECK_FALSE(e.mass_kg.valid);
  CHECK(std::isnan(e.grade_rad.value));
  CHECK_FALSE(e.grade_rad.valid);
  const auto& f = dynamic_cast<const RlsF&>(*built);
  CHECK(f.options().mass_kg == 31000.0);  // [Jia 2023] Table 1, the nominal unladen mass
}

TEST_CASE("RlsF: invalid options and buses throw", "[rls_f]") {
  SyntheticBus bus;
  const auto bad = [&](auto change) {
    RlsFOptions o;
    change(o);
    return o;
  };
  CHECK_THROWS_AS(make_rls_f(bus, bad([](RlsFOptions& o) { o.lambda = 0.0; })), InputError);
  CHECK_THROWS_AS(make_rls_f(bus, bad([](RlsFOptions& o) { o.lambda = 1.01; })), InputError);
  CHECK_THROWS_AS(make_rls_f(bus, bad([](RlsFOptions& o) { o.p0 = -1.0; })), InputError);
  CHECK_THROWS_AS(make_rls_f(bus, bad([](RlsFOptions& o) { o.initial_coeff = 0.5; })), InputError);
  CHECK_THROWS_AS(make_rls_f(bus, bad([](RlsFOptions& o) { o.max_accel_mps2 = std::nan(""); })), InputError);
  CHECK_THROWS_AS(make_rls_f(bus, bad([](RlsFOptions& o) { o.settle_s = -1.0; })), InputError);
  CHECK_THROWS_AS(make_rls_f(bus, bad([](RlsFOptions& o) { o.filter.r(1) = 0.0; })), InputError);
  // A bus without the gear (the shuttle's) is refused, naming the signal.
  const SignalSet& shuttle = message_catalog("shuttle_ev").signals();
  CHECK_THROWS_WITH(RlsF("f", bus.vehicle(), shuttle, RlsFOptions{}), Catch::Contains("the bus does not carry"));
  SignalSet empty;
  CHECK_THROWS_AS(RlsF("f", bus.vehicle(), empty, RlsFOptions{}), InputError);
}

TEST_CASE("RlsF: an exact bus gives the f it was made with", "[rls_f]") {
  SyntheticBus bus;
  RlsF est = make_rls_f(bus);
  bus.start(7.0);
  bus.f = 0.06;
  // Alternating ±0.3 m/s² (inside a_th) for 4 s each, then steady: the inertia term is exercised.
  for (int i = 0; i < 4; ++i) {
    bus.accel_mps2 = (i % 2 == 0) ? 0.3 : -0.3;
    bus.drive(est, 4.0);
  }
  bus.accel_mps2 = 0.0;
  bus.drive(est, 20.0);
  const Estimate e = est.estimate();
  REQUIRE(e.rolling_resistance_coeff.valid);
  // Exact data but the filter's â lags the steps of a by a few samples (inertia error up to
  // (m + m_rot)·0.6 m/s²/(m·g) ≈ 0.07 on those samples); 20 s steady (200 updates, λ^200 = 0.018)
  // forget them to below 0.07·0.018 = 1.3e-3; and the steady part itself is exact.
  CHECK(e.rolling_resistance_coeff.value == Approx(0.06).margin(1.3e-3));
  bus.drive(est, 20.0);
  // 20 s more: the lag's error forgotten to 0.07·λ^400 = 2.2e-5.
  CHECK(est.estimate().rolling_resistance_coeff.value == Approx(0.06).margin(5e-5));
}

TEST_CASE("RlsF: nothing is estimated before the container spans t_s = 10 s", "[rls_f]") {
  SyntheticBus bus;
  RlsF est = make_rls_f(bus);
  bus.start(7.0);
  bus.drive(est, 0.1);  // the first frame starts the chain; its next interval is the first sample (t = 0.2 s)
  bus.drive(est, 9.9);  // t = 10 s: the container spans 9.8 s
  CHECK(est.diagnostics().screened_samples == 99);
  CHECK(est.diagnostics().updates == 0);
  CHECK(est.diagnostics().stretches == 0);
  bus.drive(est, 1.0);
  CHECK(est.diagnostics().stretches == 1);
  // The buffered samples go in first, then one per frame.
  CHECK(est.diagnostics().updates == est.diagnostics().screened_samples);
  CHECK(est.estimate().rolling_resistance_coeff.valid);
}

TEST_CASE("RlsF: the screening rules hold the estimate", "[rls_f]") {
  const auto held = [](auto change, const char* what, std::uint64_t allowed) {
    INFO(what);
    SyntheticBus b;
    RlsF e = make_rls_f(b);
    b.start(7.0);
    b.drive(e, 30.0);
    const double before = e.estimate().rolling_resistance_coeff.value;
    const auto n = e.diagnostics().updates;
    REQUIRE(n > 0);
    change(b);
    b.drive(e, 30.0);
    CHECK(e.diagnostics().updates <= n + allowed);
    if (allowed == 0) CHECK(e.estimate().rolling_resistance_coeff.value == before);
    CHECK(finite(e.estimate()));
  };
  // f = 0.2 is what the data would say if they got in.
  held([](SyntheticBus& b) { b.brake = 1.0; b.f = 0.2; }, "brake switch on", 0);
  held([](SyntheticBus& b) { b.clutch = 1.0; b.f = 0.2; }, "clutch pedal down (the seed's clh_x > 18 mm)", 0);
  held([](SyntheticBus& b) { b.clutch = std::nan(""); b.f = 0.2; }, "clutch switch not available", 0);
  held([](SyntheticBus& b) { b.gear = 0; }, "neutral", 0);
  // |a| > a_th = 0.4 m/s²: the filter's â passes 0.4 within a few samples of a step to 0.45, and
  // from then on nothing gets in (30 s at 0.45 m/s² is 13.5 m/s more speed).
  held([](SyntheticBus& b) { b.accel_mps2 = 0.45; }, "acceleration above a_th", 10);
}

TEST_CASE("RlsF: a gear change restarts the 10 s container", "[rls_f]") {
  SyntheticBus bus;
  RlsF est = make_rls_f(bus);
  bus.start(7.0);
  bus.drive(est, 20.0);
  const auto n = est.diagnostics().updates;
  REQUIRE(n > 0);
  bus.gear = 5;
  bus.drive(est, 9.0);
  CHECK(est.diagnostics().updates == n);  // the new stretch is still filling its container
  bus.drive(est, 2.0);
  CHECK(est.diagnostics().updates > n);
  CHECK(est.diagnostics().stretches == 2);
}

TEST_CASE("RlsF: RLS with lambda = 0.98 forgets a surface change like a 50-sample average", "[rls_f]") {
  // [Jia 2023]'s regressor m·g·cos α is constant on a level road, so the RLS is an exponentially
  // weighted mean of the instantaneous f of eq. 3 (the extraction, §3.4): once P has settled at
  // (1 − λ), every update moves f̂ by (1 − λ) of the error, and an error left by a step in f decays
  // as λⁿ: e^−1 after 1/(1 − λ) = 50 updates.
  SyntheticBus bus;
  RlsF est = make_rls_f(bus);
  bus.start(7.0);
  bus.f = 0.06;  // sand
  bus.drive(est, 60.0);
  REQUIRE(est.estimate().rolling_resistance_coeff.value == Approx(0.06).margin(1e-9));
  bus.f = 0.045;  // cement, from the next interval on
  const auto n0 = est.diagnostics().updates;
  bus.drive(est, 5.0);
  const auto n = est.diagnostics().updates - n0;
  REQUIRE(n == 50);
  const double residual = (est.estimate().rolling_resistance_coeff.value - 0.045) / (0.06 - 0.045);
  // 0.364; P is within λ^590 ≈ 7e-6 (relative) of its steady state after the first 60 s.
  CHECK(residual == Approx(std::pow(0.98, 50)).epsilon(1e-4));
}

TEST_CASE("RlsF: bad data never gives NaN", "[rls_f]") {
  SECTION("standstill") {
    SyntheticBus bus;
    RlsF est = make_rls_f(bus);
    bus.start(0.0);
    bus.f = 0.0;  // no torque
    bus.drive(est, 30.0);
    CHECK(est.diagnostics().updates == 0);  // below min_speed
    CHECK(finite(est.estimate()));
  }
  SECTION("constant signals: zero torque at a constant speed") {
    SyntheticBus bus;
    RlsF est = make_rls_f(bus);
    bus.start(7.0);
    bus.f = 0.0;  // the torque of aero drag only: f = 0 exactly
    bus.drive(est, 30.0);
    CHECK(est.diagnostics().updates > 0);
    // The prior f̂(0) = 0.045 (weight 1/p0 = 0.01 against 1 per sample) is forgotten to ~1e-8.
    CHECK(est.estimate().rolling_resistance_coeff.value == Approx(0.0).margin(1e-6));
    CHECK(finite(est.estimate()));
  }
  SECTION("NaN speed and torque frames restart the chain and the container") {
    SyntheticBus bus;
    RlsF est = make_rls_f(bus);
    bus.start(7.0);
    bus.drive(est, 20.0);
    const auto n = est.diagnostics().updates;
    bus.nan_speed = true;
    bus.drive(est, 1.0);
    bus.nan_speed = false;
    bus.nan_torque = true;
    bus.drive(est, 5.0);
    bus.nan_torque = false;
    CHECK(est.diagnostics().updates == n);
    CHECK(finite(est.estimate()));
    bus.drive(est, 12.0);
    CHECK(est.diagnostics().updates > n);
    CHECK(est.estimate().rolling_resistance_coeff.value == Approx(0.06).margin(1e-6));
  }
  SECTION("a bus with only the three signals it needs") {
    // No friction (taken as 0: the bus's reported torque is the net torque), no switches, no EC1.
    SignalSet minimal;
    minimal.add(bus_signal::kWheelSpeed);
    minimal.add(bus_signal::kActualEngineTorque);
    minimal.add(bus_signal::kCurrentGear);
    const NominalVehicle vehicle = tracked_nominal();
    RlsF est("f", vehicle, minimal, RlsFOptions{});
    SignalSnapshot s(minimal.size());
    const double v = 7.0;
    const double m = vehicle.unladen_mass_kg;
    const double force = m * kGravity * 0.05 + 0.5 * vehicle.air_density_kgpm3 * vehicle.drag_area_m2 * v * v;
    const double torque = force * vehicle.wheel_radius_m / (vehicle.overall_ratio(4) * vehicle.driveline_efficiency(4));
    double t = 0.0;
    for (int k = 0; k < 300; ++k) {
      t += 0.1;
      s.set(1, torque / vehicle.reference_torque_nm, t);
      est.update(t, s);
      s.set(2, 4.0, t);
      est.update(t, s);
      s.set(0, v, t);
      est.update(t, s);
    }
    CHECK(est.estimate().rolling_resistance_coeff.valid);
    CHECK(est.estimate().rolling_resistance_coeff.value == Approx(0.05).margin(1e-6));
  }
  SECTION("a signal never received: no update") {
    SyntheticBus bus;
    RlsF est = make_rls_f(bus);
    SignalSnapshot s(bus.signals().size());
    const std::size_t speed = bus.signals().find(bus_signal::kWheelSpeed);
    for (int k = 1; k <= 300; ++k) {
      s.set(speed, 7.0, 0.1 * k);  // speed only: no torque, no gear
      est.update(0.1 * k, s);
    }
    CHECK(est.diagnostics().updates == 0);
    CHECK(finite(est.estimate()));
  }
}

TEST_CASE("RlsF: a turn seen in the GNSS track empties the container", "[rls_f]") {
  // [Jia 2023] §3: the heading may change by at most gamma_th = 5° over a stretch. On the
  // j1939_truck_gnss bus the heading is the bearing of GNSS chords (25 m by default).
  SyntheticBus bus("j1939_truck_gnss");
  RlsF est = make_rls_f(bus);
  bus.start(7.0);
  const double lat0 = 48.137, lon0 = 11.575;
  const double m_per_deg = kDegToRad * kEarthRadiusM;
  double north = 0.0, east = 0.0, heading = 0.0;  // due north first
  const auto drive_with_fixes = [&](double duration_s, double turn_rate_radps) {
    for (int s = 0; s < static_cast<int>(duration_s); ++s) {
      bus.drive(est, 1.0);
      heading += turn_rate_radps;
      north += 7.0 * std::cos(heading);
      east += 7.0 * std::sin(heading);
      bus.send(est, bus_signal::kGnssLongitude, lon0 + east / (m_per_deg * std::cos(lat0 * kDegToRad)));
      bus.send(est, bus_signal::kGnssLatitude, lat0 + north / m_per_deg);
    }
  };
  drive_with_fixes(30.0, 0.0);
  const auto n = est.diagnostics().updates;
  REQUIRE(n > 0);
  CHECK(est.diagnostics().heading_rejections == 0);
  // A 90° turn over 15 s (6°/s): the chords' bearings differ by far more than 5° within the stretch.
  drive_with_fixes(15.0, 6.0 * kDegToRad);
  CHECK(est.diagnostics().heading_rejections > 0);
  const auto after_turn = est.diagnostics().updates;
  CHECK(after_turn - n < 50);  // updates stopped within the turn's first chords
  drive_with_fixes(30.0, 0.0);
  CHECK(est.diagnostics().updates > after_turn);  // straight again: a new stretch
}

}  // namespace wb
