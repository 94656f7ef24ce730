// rls_f: the rolling-resistance coefficient of the tracked vehicle by RLS on screened stretches
// ([Jia 2023]; estimators/rls_f.hpp). Two halves: a synthetic bus fed frame by frame (the screening
// rules, the RLS's memory, bad data: fast and exact), and closed-loop runs of the real plant
// (scenario TOML written here, tracked_31t on cement).

#include <catch2/catch.hpp>
#include <algorithm>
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

/// A closed-loop run of the real plant: tracked_31t at 25 km/h (4th gear) on a level, straight
/// road, by default cement, f = 0.045 ([Jia 2023]: the test site's cement), the accessories and the
/// tracks' speed term switched off in the truth (what the method does not model: see the docs).
/// The cycle: standing 2 s, up to 25 km/h by 40 s, held to `duration_s`.
struct TrackedRunSpec {
  std::string preset = "ideal";           // sensors.preset
  double duration_s = 150.0;              // [s]
  int speed_kmh = 25;                     // the speed held [km/h]
  std::string catalog = "j1939_truck";    // scenario.catalog
  std::string road = "grade_pct = 0.0\nsurface = \"cement\"\n";  // the [road] table's lines
  std::string estimator;                  // more lines of the [[estimator]] table
};

/// One sample of the estimate, at an estimator update.
struct TracePoint {
  double t_s, distance_m, coeff;
  bool valid;
};

struct TrackedRun {
  RunResult result;
  RlsFDiagnostics diagnostics;
  double final_coeff = std::nan("");
  bool valid = false;
  std::vector<TracePoint> trace;  // one point per wheel-speed frame
};

TrackedRun run_tracked(const TrackedRunSpec& spec) {
  test::TempDir dir;
  dir.write("cycle.csv", "t_s,speed_kmh\n0,0\n2,0\n40," + std::to_string(spec.speed_kmh) + "\n" +
                             std::to_string(static_cast<int>(spec.duration_s)) + "," + std::to_string(spec.speed_kmh) + "\n");
  const std::string path = dir.write("scenario.toml", R"([scenario]
name = "rls_f_tracked"
vehicle = ")" + test::library_dir() + R"(/vehicles/tracked_31t.toml"
catalog = ")" + spec.catalog + R"("
tick_s = 0.01
seed = 1

[road]
)" + spec.road + R"(
[driver]
cycle = "cycle.csv"

[sensors]
preset = ")" + spec.preset + R"("

[truth]
accessory_scale = 0
rolling_resistance_per_kmh = 0

[metrics]
score_after_s = 60

[[estimator]]
type = "rls_f"
)" + spec.estimator);
  const ScenarioSpec scenario = load_scenario(path);
  TrackedRun run;
  const SignalSet& signals = message_catalog(scenario.vehicle.catalog).signals();
  const std::size_t speed = signals.find(bus_signal::kWheelSpeed);
  std::uint64_t frames = 0;
  double distance_m = 0.0, last_t_s = 0.0;
  RunSinks sinks;
  sinks.after_update = [&](std::size_t, const Estimator& estimator, const SignalSnapshot& snapshot) {
    const auto& f = dynamic_cast<const RlsF&>(estimator);
    run.diagnostics = f.diagnostics();
    run.final_coeff = f.estimate().rolling_resistance_coeff.value;
    run.valid = f.estimate().rolling_resistance_coeff.valid;
    const SignalValue& v = snapshot.get(speed);
    if (v.count == frames) return;
    frames = v.count;
    if (std::isfinite(v.value)) distance_m += v.value * (v.t_s - last_t_s);  // sensors as they are
    last_t_s = v.t_s;
    run.trace.push_back({v.t_s, distance_m, run.final_coeff, run.valid});
  };
  run.result = run_closed_loop(scenario, sinks);
  return run;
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
  SECTION("a bus with an accelerometer: its specific force is the filter's input") {
    // The seed's filter (F33 = 0, u the accelerometer): with u = a exactly, â = a and f is exact;
    // a NaN accelerometer frame falls back to the random-walk step.
    SignalSet set;
    set.add(bus_signal::kWheelSpeed);
    set.add(bus_signal::kActualEngineTorque);
    set.add(bus_signal::kCurrentGear);
    set.add(bus_signal::kLongitudinalAccel);
    const NominalVehicle vehicle = tracked_nominal();
    RlsF est("f", vehicle, set, RlsFOptions{});
    SignalSnapshot s(set.size());
    const double m = vehicle.unladen_mass_kg;
    double v = 6.0, t = 0.0;
    for (int k = 0; k < 400; ++k) {
      const double a = (k / 40) % 2 == 0 ? 0.2 : -0.2;  // ±0.2 m/s², 4 s each
      const double v1 = v + a * 0.1;
      const double aero = 0.5 * vehicle.air_density_kgpm3 * vehicle.drag_area_m2 * (v * v + v * v1 + v1 * v1) / 3.0;
      const double force = m * kGravity * 0.05 + aero + (m + vehicle.reflected_mass_kg(4)) * a;
      const double torque = force * vehicle.wheel_radius_m / (vehicle.overall_ratio(4) * vehicle.driveline_efficiency(4));
      t += 0.1;
      s.set(1, torque / vehicle.reference_torque_nm, t);
      est.update(t, s);
      s.set(2, 4.0, t);
      est.update(t, s);
      s.set(3, k == 210 ? std::nan("") : a, t);  // level road: the specific force is a
      est.update(t, s);
      s.set(0, v1, t);
      est.update(t, s);
      v = v1;
      REQUIRE(finite(est.estimate()));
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

namespace wb {

// The tolerance of the noise-free runs, in 4th gear at 25 km/h: the bus's percent torques are 1 %
// of T_ref = 2300 N·m per bit, so SPN 513 and SPN 514 are each within ±11.5 N·m and the net torque
// within ±23 N·m; in steady driving the torque hardly moves, so that rounding is a bias, not
// noise: Δf ≤ 23 N·m·i_4·η_4/(r·m·g) = 23·6.71·0.75/(0.283·31000·9.80665) = 1.35e-3. Nothing else
// differs between the plant and the method here (level straight road, no accessories, no speed
// term, the nominal inertias are the plant's); the filter's lag and the driveline's transients add
// < 0.05e-3 once the speed is held. (Measured: +0.48e-3 at 25 km/h; −0.77e-3 at 20 km/h, +0.41e-3 at
// 28 km/h: the sign wanders with the torque's rounding, as a quantisation error does.)
constexpr double kQuantisationTolerance = 1.4e-3;

TEST_CASE("RlsF: the real plant, noise-free, on cement", "[rls_f]") {
  const TrackedRun run = run_tracked({});
  REQUIRE(run.result.ok);
  const EstimatorMetrics& m = run.result.metrics.at(0);
  INFO("final error " << m.final_rolling_resistance_error << ", rms " << m.rolling_resistance_rms_error
       << ", updates " << run.diagnostics.updates << ", stretches " << run.diagnostics.stretches);
  CHECK(run.valid);
  CHECK(m.final_rolling_resistance_error == Approx(0.0).margin(kQuantisationTolerance));
  CHECK(m.rolling_resistance_rms_error < kQuantisationTolerance);
  CHECK(run.diagnostics.stretches == 1);  // one stretch: from 10 s after the last shift to the end
}

TEST_CASE("RlsF: the real plant with production sensors, on cement", "[rls_f]") {
  // The band from the production preset (docs/can_bus.md), 4th gear at 25 km/h, k = i_4·η_4/(r·m·g)
  // = 5.85e-5 per N·m of net torque:
  //  - scale errors: SPN 513 reads +3 % of the indicated torque (net 774 + friction 161 N·m at
  //    1572 rpm), SPN 514 +5 % of the friction; their 1 % biases cancel in the difference:
  //    +0.03·935 − 0.05·161 = +20 N·m → a bias of +1.17e-3;
  //  - the torque's drift, a random walk of 0.05 % of T_ref per √s: σ = 1.15 N·m·√200 = 16 N·m at
  //    the end (the RLS's 5 s memory does not average it) → σ 0.95e-3;
  //  - white torque noise (1 % per frame, 5 frames per sample, through the RLS's (1 − λ)/(1 + λ)):
  //    σ 0.06e-3; the wheel speed's σ 0.02 m/s through the filter and the RLS: â's σ 1.3e-3 m/s²
  //    (simulated with the filter's defaults) → σ 0.14e-3; its +1 % scale and 20 ms latency: nothing
  //    at a held speed (aero +2 % of 80 N: 5e-6);
  //  - the torque's rounding as above, ±1.35e-3 at most.
  // So f̂ − f = +1.17e-3 ± (1.35e-3 + 3·0.96e-3) = +1.17e-3 ± 4.2e-3.
  TrackedRunSpec spec;
  spec.preset = "production";
  spec.duration_s = 200.0;
  const TrackedRun run = run_tracked(spec);
  REQUIRE(run.result.ok);
  const EstimatorMetrics& m = run.result.metrics.at(0);
  INFO("final error " << m.final_rolling_resistance_error << ", rms " << m.rolling_resistance_rms_error
       << ", updates " << run.diagnostics.updates << ", stretches " << run.diagnostics.stretches);
  CHECK(run.valid);
  CHECK(m.final_rolling_resistance_error == Approx(1.17e-3).margin(4.2e-3));
  CHECK(m.rolling_resistance_rms_error < 1.17e-3 + 4.2e-3);
}

TEST_CASE("RlsF: the real plant from cement onto sand and back", "[rls_f]") {
  // [Jia 2023]'s two surfaces (sand 0.06, cement 0.045) on one straight level road: the RLS's
  // memory of 50 samples (5 s) follows each; no shift, and the step in resistance (0.015·m·g =
  // 4.6 kN, a deceleration of 0.12 m/s²) stays inside a_th, so the stretch is not broken.
  TrackedRunSpec spec;
  spec.duration_s = 300.0;
  spec.road = "grade_pct = 0.0\n\n[[road.surfaces]]\nfrom_m = 0\nsurface = \"cement\"\n\n"
              "[[road.surfaces]]\nfrom_m = 400\nsurface = \"sand\"\n\n"
              "[[road.surfaces]]\nfrom_m = 1400\nsurface = \"cement\"\n";
  const TrackedRun run = run_tracked(spec);
  REQUIRE(run.result.ok);
  const TracePoint* end_of_sand = nullptr;
  for (const TracePoint& p : run.trace) {
    if (p.distance_m < 1395.0) end_of_sand = &p;
  }
  REQUIRE(end_of_sand != nullptr);
  REQUIRE(run.trace.back().distance_m > 1700.0);
  INFO("at " << end_of_sand->distance_m << " m: " << end_of_sand->coeff << "; at the end " << run.final_coeff);
  // On sand 4th gear still (1026 N·m at 1572 rpm): the same quantisation bound.
  CHECK(end_of_sand->valid);
  CHECK(end_of_sand->coeff == Approx(0.06).margin(kQuantisationTolerance));
  CHECK(run.final_coeff == Approx(0.045).margin(kQuantisationTolerance));
  CHECK(run.diagnostics.stretches == 1);
}

TEST_CASE("RlsF: the heading rule on the real plant's GNSS track", "[rls_f]") {
  // A 90° turn of 40 m radius at 700 m (its 63 m take 9 s at 25 km/h): the tracks' skid-steering
  // resistance (docs/models.md) is not rolling resistance, and [Jia 2023]'s 5° rule keeps it out.
  // Without GNSS the turn's samples get in; with it (ideal sensors) the chords see the turn, and the
  // samples wait for their chord, so none of the turn's gets in: the error stays the quantisation's.
  // Measured: the worst error within 30 s of the turn's start 0.0125 without GNSS, 0.00048 with.
  const auto turn_run = [](const std::string& catalog) {
    TrackedRunSpec spec;
    spec.duration_s = 220.0;
    spec.catalog = catalog;
    spec.road = "grade_pct = 0.0\nsurface = \"cement\"\n\n[[road.turns]]\nstart_m = 700\nangle_deg = 90\n"
                "radius_m = 40\ndirection = \"left\"\n";
    return run_tracked(spec);
  };
  // The largest error from the turn's start to 30 s after it (the turn plus the RLS's memory).
  const auto worst_after_turn = [](const TrackedRun& run) {
    double worst = 0.0;
    double t_turn = -1.0;
    for (const TracePoint& p : run.trace) {
      if (t_turn < 0.0 && p.distance_m >= 700.0) t_turn = p.t_s;
      if (t_turn >= 0.0 && p.t_s <= t_turn + 30.0) worst = std::max(worst, std::abs(p.coeff - 0.045));
    }
    return worst;
  };
  const TrackedRun blind = turn_run("j1939_truck");
  const TrackedRun seeing = turn_run("j1939_truck_gnss");
  REQUIRE(blind.result.ok);
  REQUIRE(seeing.result.ok);
  INFO("worst error after the turn: without GNSS " << worst_after_turn(blind) << ", with " << worst_after_turn(seeing)
       << "; heading rejections " << seeing.diagnostics.heading_rejections << ", stretches "
       << seeing.diagnostics.stretches);
  CHECK(blind.diagnostics.heading_rejections == 0);
  CHECK(seeing.diagnostics.heading_rejections > 0);
  CHECK(seeing.diagnostics.stretches >= 2);  // the turn broke the stretch
  CHECK(worst_after_turn(seeing) < kQuantisationTolerance);
  CHECK(worst_after_turn(blind) > 2.0 * kQuantisationTolerance);
  // Straight again, both end on the cement's f.
  CHECK(seeing.final_coeff == Approx(0.045).margin(kQuantisationTolerance));
}

TEST_CASE("RlsF: GNSS heading chords with production sensors", "[rls_f]") {
  // The seed's DGPS was good to centimetres; the production preset's GNSS has σ = 2 m per axis, so
  // a 25 m chord's bearing has σ ≈ √2·2/25 = 6.5°, beyond the 5° rule: most stretches break on a
  // straight road. A 100 m chord (σ 1.6°; two chords differ by σ 2.3°) keeps most of them, at the
  // price of a turn seen up to 100 m late (the samples wait that long for their chord).
  // Measured (seed 1): 25 m, 530 updates and 12 broken stretches; 100 m, 1338 and 1.
  const auto run_with_chord = [](const char* chord_m) {
    TrackedRunSpec spec;
    spec.preset = "production";
    spec.duration_s = 200.0;
    spec.catalog = "j1939_truck_gnss";
    spec.estimator = std::string("heading_chord_m = ") + chord_m + "\n";
    return run_tracked(spec);
  };
  const TrackedRun short_chords = run_with_chord("25");
  const TrackedRun long_chords = run_with_chord("100");
  REQUIRE(short_chords.result.ok);
  REQUIRE(long_chords.result.ok);
  INFO("25 m: " << short_chords.diagnostics.updates << " updates, " << short_chords.diagnostics.heading_rejections
       << " heading rejections; 100 m: " << long_chords.diagnostics.updates << " updates, "
       << long_chords.diagnostics.heading_rejections << " heading rejections");
  CHECK(short_chords.diagnostics.heading_rejections > 0);
  CHECK(long_chords.diagnostics.heading_rejections < short_chords.diagnostics.heading_rejections);
  CHECK(long_chords.diagnostics.updates > 2 * short_chords.diagnostics.updates);
  // The band of the production test above holds with the long chords.
  CHECK(long_chords.result.metrics.at(0).final_rolling_resistance_error == Approx(1.17e-3).margin(4.2e-3));
}

}  // namespace wb
