// akf ([Eriksson 2009]'s adaptive Kalman filter) against a synthetic bus (gates, robustness) and
// against the real plant through sensors, bus and decoder (recovery, noise, the seed's bias), on
// the vehicle closest to the thesis's: the Scania-class tractor_6x2_trailer ("Mago", 6x2 with a
// semi-trailer, OptiCruise).

#include "estimators/akf.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/units.hpp"
#include "estimators/estimator_registry.hpp"
#include "can/message_catalog.hpp"
#include "driveline/driveline.hpp"
#include "scenarios/closed_loop_runner.hpp"
#include "scenarios/scenario_loader.hpp"
#include "tests/support/temp_dir.hpp"

namespace wb {
namespace {

// ---------------------------------------------------------------------------------------------
// The tractor as a calibration believes it, and scenarios of it.

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The tractor file with the trailer's tyres on the tractor's rolling resistance and no speed term:
/// the nominal vehicle's resistance model (one C_r, no f_1) made true. With driveline = "rigid"
/// and no accessories this is exactly the model akf assumes, less its own simplifications.
std::string textbook_tractor(const test::TempDir& dir) {
  std::string text = read_file(test::library_dir() + "/vehicles/tractor_6x2_trailer.toml");
  text = std::regex_replace(text, std::regex("rolling_resistance_per_kmh = 0\\.00003"), "rolling_resistance_per_kmh = 0.0");
  text = std::regex_replace(text, std::regex("rolling_resistance_coeff = 0\\.0050 "), "rolling_resistance_coeff = 0.0055 ");
  REQUIRE(text.find("0.00003") == std::string::npos);
  return dir.write("tractor_textbook.toml", text);
}

struct TractorRun {
  double payload_kg = 24000.0;  // 40 t in all: "Mago" with its 32 t semi-trailer ([Eriksson 2009] §1.2)
  std::string sensors = "ideal";
  double grade_pct = 0.0;
  std::string estimators = "[[estimator]]\ntype = \"akf\"\n";  // [[estimator]] tables
};

/// The tractor through the heavy-duty UDDS (1060 s), rigid driveline, no accessories.
ScenarioSpec tractor_scenario(const test::TempDir& dir, const TractorRun& r) {
  const std::string vehicle = textbook_tractor(dir);
  std::ostringstream s;
  s << "[scenario]\nname = \"akf_tractor\"\nvehicle = \"" << vehicle << "\"\ntick_s = 0.01\nseed = 1\ndriveline = \"rigid\"\n"
    << "[truth]\npayload_kg = " << r.payload_kg << "\naccessory_scale = 0.0\n"
    << "[road]\ngrade_pct = " << r.grade_pct << "\n"
    << "[driver]\ncycle = \"" << test::library_dir() << "/cycles/udds_hdv_heavy_duty.csv\"\n"
    << "[sensors]\npreset = \"" << r.sensors << "\"\n"
    << r.estimators;
  return load_scenario(dir.write("scenario.toml", s.str()));
}

/// A force error's effect on akf's output, propagated exactly through the filter's own gains. The
/// gains do not depend on the force (K = P·a/(R + a·P·a), P from a and Q alone), so θ̂ is linear in
/// the force: a force error ΔF_k on hit k moves the state by
///   Δθ_k = (1 − K_k·(a_k + g·C_r))·Δθ_{k−1} + K_k·ΔF_k,   K_k = P_k·a_k/R (P_k after the update)
/// (the a·θ̂ and θ̂·g·C_r of F_tot both take θ̂_{k−1}), and the output, the running mean of θ̂ over
/// the hits after the burn-in, by the mean of Δθ over them. ΔF enters as the filter sees it,
/// through the same low-pass (eq. 3.4) on every tick.
struct ForceErrorResponse {
  double filtered_n = 0.0;  // LP[ΔF] [N]
  bool started = false;
  double delta_kg = 0.0;    // Δθ now [kg]
  double sum_kg = 0.0;      // Σ Δθ over the hits in the mean [kg]
  void on_tick(double alpha, double force_error_n) {
    filtered_n = started ? (1.0 - alpha) * filtered_n + alpha * force_error_n : force_error_n;
    started = true;
  }
  void on_hit(double gain, double regressor, bool in_mean) { step(1.0 - gain * regressor, gain * filtered_n, in_mean); }
  /// Δθ_k = ρ·Δθ_{k−1} + increment.
  void step(double rho, double increment_kg, bool in_mean) {
    delta_kg = rho * delta_kg + increment_kg;
    if (in_mean) sum_kg += delta_kg;
  }
};

/// What one akf did over a run, and the response of its output to two force errors.
struct AkfRecord {
  AkfDiagnostics diagnostics;
  Estimate estimate;
  std::uint64_t seen_ticks = 0, seen_hits = 0;
  std::uint64_t mean_hits = 0;
  ForceErrorResponse excess;    // F_lossless − F_η: what leaving η out adds
  ForceErrorResponse friction;  // the friction signal's error (1 % steps, 4 Hz) against the engine's map
  ForceErrorResponse slope;     // the slope force m·g·sin α the filter leaves out (F_slope = 0, §6.2)
  /// The output's shift by `r` [kg].
  double shift_kg(const ForceErrorResponse& r) const { return mean_hits > 0 ? r.sum_kg / static_cast<double>(mean_hits) : 0.0; }
};

/// Runs `scenario` and records every akf in it (by scenario order).
/// `slope_force_n`: the true m·g·sin α, for AkfRecord::slope.
std::vector<AkfRecord> run_akf(const ScenarioSpec& scenario, double* true_mass_kg = nullptr, double slope_force_n = 0.0) {
  std::vector<AkfRecord> records(scenario.estimators.size());
  const NominalVehicle nominal = nominal_vehicle(scenario.vehicle);
  const SignalSet& bus = message_catalog(scenario.vehicle.catalog).signals();
  const std::size_t engine_speed = bus.find(bus_signal::kEngineSpeed);
  const std::size_t friction = bus.find(bus_signal::kNominalFrictionTorque);
  const std::unique_ptr<PrimeMover> engine = make_prime_mover(scenario.vehicle.params.driveline.prime_mover);
  RunSinks sinks;
  sinks.after_update = [&](std::size_t i, const Estimator& estimator, const SignalSnapshot& snapshot) {
    const auto& akf = dynamic_cast<const Akf&>(estimator);
    AkfRecord& rec = records[i];
    const AkfDiagnostics& d = akf.diagnostics();
    const AkfOptions& o = akf.options();
    if (d.ticks != rec.seen_ticks) {
      rec.seen_ticks = d.ticks;
      rec.excess.on_tick(o.lowpass_alpha, d.lossless_drive_force_n * (1.0 - d.efficiency_applied));
      double friction_error_n = 0.0;
      if (d.engaged) {
        // the friction the bus last said against the engine's at its speed now (the truth's map)
        const double said_nm = snapshot.value(friction) * nominal.reference_torque_nm;
        const double true_nm = engine->internal_loss_torque_nm(snapshot.value(engine_speed), 0.0);
        friction_error_n = -(said_nm - true_nm) * nominal.overall_ratio(d.gear) / d.wheel_radius_m * d.efficiency_applied;
      }
      rec.friction.on_tick(o.lowpass_alpha, friction_error_n);
      rec.slope.on_tick(o.lowpass_alpha, slope_force_n);
    }
    if (d.hits != rec.seen_hits) {
      rec.seen_hits = d.hits;
      const bool in_mean = static_cast<double>(d.hits) > std::round(o.burn_in_s / o.sample_period_s);
      if (in_mean) ++rec.mean_hits;
      const double a = d.accel_mps2;
      const double gain = d.filter_variance_kg2 * a / o.measurement_noise_n2;
      const double regressor = a + kGravity * nominal.rolling_resistance_coeff;
      rec.excess.on_hit(gain, regressor, in_mean);
      rec.friction.on_hit(gain, regressor, in_mean);
      rec.slope.on_hit(gain, regressor, in_mean);
    }
    rec.diagnostics = d;
    rec.estimate = akf.estimate();
  };
  const RunResult result = run_closed_loop(scenario, sinks);
  REQUIRE(result.ok);
  if (true_mass_kg) *true_mass_kg = result.true_mass_kg;
  return records;
}

// ---------------------------------------------------------------------------------------------
// A synthetic J1939 bus for the gate and robustness tests.

/// Every signal akf reads.
SignalSet full_signals() {
  SignalSet s;
  for (const SignalName n : {bus_signal::kOutputShaftSpeed, bus_signal::kActualEngineTorque, bus_signal::kEngineSpeed,
                             bus_signal::kWheelSpeed, bus_signal::kBrakeSwitch, bus_signal::kDrivelineEngaged,
                             bus_signal::kClutchSwitch, bus_signal::kCurrentGear, bus_signal::kNominalFrictionTorque,
                             bus_signal::kFrontAxleSpeed, bus_signal::kRearLeftWheelRelativeSpeed,
                             bus_signal::kRearRightWheelRelativeSpeed}) {
    s.add(n);
  }
  return s;
}

/// A signal set without `drop` (and, optionally, without more).
SignalSet signals_without(std::initializer_list<SignalName> drop) {
  SignalSet s;
  for (const SignalName n : {bus_signal::kOutputShaftSpeed, bus_signal::kActualEngineTorque, bus_signal::kEngineSpeed,
                             bus_signal::kWheelSpeed, bus_signal::kBrakeSwitch, bus_signal::kDrivelineEngaged,
                             bus_signal::kClutchSwitch, bus_signal::kCurrentGear, bus_signal::kNominalFrictionTorque,
                             bus_signal::kFrontAxleSpeed, bus_signal::kRearLeftWheelRelativeSpeed,
                             bus_signal::kRearRightWheelRelativeSpeed}) {
    bool dropped = false;
    for (const SignalName d : drop) dropped = dropped || d.name == n.name;
    if (!dropped) s.add(n);
  }
  return s;
}

/// What the synthetic vehicle does at t: its speed and acceleration, and the driver's switches.
struct SyntheticState {
  double v = 15.0, a = 0.0;
  int gear = 6;
  bool brake = false, engaged = true;
  double clutch_slip = 0.0;  // engine speed above i_v·ω_p, a fraction
  double wheel_slip = 0.0;   // driven rear wheels ahead of the front axle, a fraction
  bool torque_nan = false;
};

/// Frames of the J1939 messages at their rates, with values consistent with F = m·a on the level
/// (lossless driveline: what akf assumes by default): EEC1 20 ms, ETC1 10 ms, CCVS1, ETC2 and EBC2
/// 100 ms, EEC3 250 ms.
class SyntheticBus {
 public:
  SyntheticBus(const NominalVehicle& v, const SignalSet& signals, double mass_kg)
      : v_(v), signals_(signals), snapshot_(signals.size()), mass_kg_(mass_kg) {}

  /// The snapshot as the last frame left it.
  const SignalSnapshot& snapshot() const { return snapshot_; }
  /// Drives `est` from t0 to t1 with `state(t)`.
  void drive(Estimator& est, double t0_s, double t1_s, const std::function<SyntheticState(double)>& state) {
    for (long k = std::lround(t0_s * 100.0); k < std::lround(t1_s * 100.0); ++k) {
      const double t = static_cast<double>(k) * 0.01;
      const SyntheticState x = state(t);
      const double r = v_.wheel_radius_m, i0 = v_.final_drive_ratio;
      const double ig = v_.gear_ratios[static_cast<std::size_t>(x.gear - 1)];
      // the driven (rear) wheels run ahead by the slip: the output shaft and CCVS1 see it, the front axle not
      const double omega_p = x.v * (1.0 + x.wheel_slip) * i0 / r;
      const double omega_e = ig * omega_p * (1.0 + x.clutch_slip);
      const double ratio = v_.overall_ratio(x.gear);
      const double m_rot = ((v_.prime_mover_inertia_kgm2 + v_.gearbox_inertia_kgm2) * ratio * ratio + v_.wheel_inertia_kgm2) / (r * r);
      const double force = (mass_kg_ + m_rot) * x.a + mass_kg_ * kGravity * v_.rolling_resistance_coeff +
                           0.5 * v_.air_density_kgpm3 * v_.drag_area_m2 * x.v * x.v;
      const double net_nm = x.engaged && !x.brake ? force * r / ratio : 0.0;
      constexpr double kFriction = 0.06;
      const auto send = [&](std::initializer_list<std::pair<SignalName, double>> values) {
        for (const auto& [name, value] : values) {
          const std::size_t i = signals_.find(name);
          if (i != SignalSet::kAbsent) snapshot_.set(i, value, t);
        }
        est.update(t, snapshot_);
      };
      send({{bus_signal::kOutputShaftSpeed, omega_p}, {bus_signal::kDrivelineEngaged, x.engaged ? 1.0 : 0.0}});
      if (k % 2 == 0) {
        send({{bus_signal::kActualEngineTorque, x.torque_nan ? std::nan("") : net_nm / v_.reference_torque_nm + kFriction},
              {bus_signal::kEngineSpeed, omega_e}});
      }
      if (k % 10 == 0) {
        send({{bus_signal::kWheelSpeed, x.v * (1.0 + x.wheel_slip)}, {bus_signal::kBrakeSwitch, x.brake ? 1.0 : 0.0},
              {bus_signal::kClutchSwitch, 0.0}});
        send({{bus_signal::kCurrentGear, x.engaged ? static_cast<double>(x.gear) : 0.0}});
        send({{bus_signal::kFrontAxleSpeed, x.v}, {bus_signal::kRearLeftWheelRelativeSpeed, x.v * x.wheel_slip},
              {bus_signal::kRearRightWheelRelativeSpeed, x.v * x.wheel_slip}});
      }
      if (k % 25 == 0) send({{bus_signal::kNominalFrictionTorque, kFriction}});
    }
  }

 private:
  const NominalVehicle& v_;
  const SignalSet& signals_;
  SignalSnapshot snapshot_;
  double mass_kg_;
};

/// A sinusoidal acceleration of ±0.3 m/s² at 0.1 Hz about 15 m/s in 6th gear.
SyntheticState excited(double t) {
  SyntheticState x;
  const double w = 2.0 * kPi * 0.1;
  x.a = 0.3 * std::sin(w * t);
  x.v = 15.0 - 0.3 / w * std::cos(w * t);
  return x;
}

NominalVehicle tractor_nominal() {
  const test::TempDir dir;
  return nominal_vehicle(tractor_scenario(dir, TractorRun{}).vehicle);
}

bool finite_or_nan_invalid(const EstimatedQuantity& q) {
  return (std::isfinite(q.value) && q.value > 0.0) || (std::isnan(q.value) && !q.valid);
}

}  // namespace

TEST_CASE("akf: construction, defaults and invalid options", "[akf]") {
  const NominalVehicle tractor = tractor_nominal();
  const SignalSet signals = full_signals();
  Akf est("akf", tractor, signals, AkfOptions{});
  CHECK(est.name() == "akf");
  CHECK(std::isnan(est.estimate().mass_kg.value));  // the running mean has no hit yet
  CHECK_FALSE(est.estimate().mass_kg.valid);
  CHECK_FALSE(est.estimate().grade_rad.valid);
  CHECK_FALSE(est.estimate().rolling_resistance_coeff.valid);
  CHECK(est.diagnostics().filter_mass_kg == 30000.0);  // θ(0) of [Eriksson 2009] §6.2
  CHECK(est.diagnostics().wheel_radius_m == tractor.wheel_radius_m);
  const auto make = [&](auto edit) {
    AkfOptions o;
    edit(o);
    return Akf("x", tractor, signals, o);
  };
  CHECK_THROWS_AS(make([](AkfOptions& o) { o.lowpass_alpha = 0.0; }), InputError);
  CHECK_THROWS_AS(make([](AkfOptions& o) { o.measurement_noise_n2 = -1.0; }), InputError);
  CHECK_THROWS_AS(make([](AkfOptions& o) { o.initial_mass_kg = std::nan(""); }), InputError);
  CHECK_THROWS_AS(make([](AkfOptions& o) { o.sample_period_s = 0.5; }), InputError);
  const EstimatorInfo* info = find_estimator("akf");
  REQUIRE(info != nullptr);
  CHECK(info->summary.find("Eriksson 2009") != std::string::npos);
}

TEST_CASE("akf: a bus without a signal it needs is refused, naming the signal", "[akf]") {
  const NominalVehicle tractor = tractor_nominal();
  const EstimatorInfo* info = find_estimator("akf");
  REQUIRE(info != nullptr);
  const EstimatorParameters defaults = EstimatorParameters::defaults(info->parameters);
  for (const SignalName needed : {bus_signal::kOutputShaftSpeed, bus_signal::kActualEngineTorque,
                                  bus_signal::kEngineSpeed, bus_signal::kWheelSpeed, bus_signal::kBrakeSwitch}) {
    INFO(needed.name);
    const SignalSet bus = signals_without({needed});
    CHECK_THROWS_WITH(Akf("x", tractor, bus, AkfOptions{}), Catch::Contains(std::string(needed.name)));
    CHECK_THROWS_WITH(make_estimator("akf", "x", defaults, tractor, bus), Catch::Contains(std::string(needed.name)));
    CHECK_THROWS_AS(make_estimator("akf", "x", defaults, tractor, bus), InputError);
  }
  // the driveline state: one of two will do, neither is refused
  CHECK_NOTHROW(Akf("x", tractor, signals_without({bus_signal::kDrivelineEngaged}), AkfOptions{}));
  CHECK_NOTHROW(Akf("x", tractor, signals_without({bus_signal::kClutchSwitch}), AkfOptions{}));
  const SignalSet neither = signals_without({bus_signal::kDrivelineEngaged, bus_signal::kClutchSwitch});
  CHECK_THROWS_WITH(Akf("x", tractor, neither, AkfOptions{}), Catch::Contains("driveline_engaged"));
  CHECK_THROWS_AS(make_estimator("akf", "x", defaults, tractor, neither), InputError);
}

TEST_CASE("akf: on its own model it finds the mass; each gate holds θ̂", "[akf]") {
  // The synthetic bus obeys the filter's own equation (lossless, level, no quantisation), so θ̂
  // converges to the mass; the tolerance is the 0.41 Hz low-pass's phase against the 10 ms
  // resampling offsets between EEC1 and ETC1 (a few 0.01 %), far inside 0.5 %.
  const NominalVehicle tractor = tractor_nominal();
  const SignalSet signals = full_signals();
  constexpr double kMass = 36000.0;
  Akf est("akf", tractor, signals, AkfOptions{});
  SyntheticBus bus(tractor, signals, kMass);
  bus.drive(est, 0.0, 300.0, excited);
  INFO("θ̂ = " << est.diagnostics().filter_mass_kg << " kg, mean " << est.estimate().mass_kg.value << " kg");
  CHECK(est.diagnostics().filter_mass_kg == Approx(kMass).epsilon(0.005));
  CHECK(est.estimate().mass_kg.valid);
  CHECK(est.diagnostics().gated_driveline == 0);
  double t = 300.0;
  const auto gated = [&](const char* what, std::function<void(SyntheticState&)> edit, std::uint64_t AkfDiagnostics::*counter) {
    INFO(what);
    const double theta = est.diagnostics().filter_mass_kg;
    const std::uint64_t hits = est.diagnostics().hits;
    const std::uint64_t before = est.diagnostics().*counter;
    bus.drive(est, t, t + 10.0, [&](double time) {
      SyntheticState x = excited(time);
      edit(x);
      return x;
    });
    // K = 0 on every tick (the window's first tick still holds the frames before it: one hit more)
    CHECK(est.diagnostics().hits - hits <= 1);
    CHECK(est.diagnostics().filter_mass_kg == Approx(theta).epsilon(1e-5));  // θ̂ held (§6.2)
    CHECK(est.diagnostics().*counter - before >= 480);      // off on (nearly) all of the 500 ticks
    bus.drive(est, t + 10.0, t + 30.0, excited);            // and back on afterwards
    CHECK(est.diagnostics().hits > hits);
    t += 30.0;
  };
  // (each disturbance breaks F = m·a for the filters, so each is one the model misses: the brake's
  // force; an open driveline that does not coast, as this script's, is one braked in neutral)
  gated("brake", [](SyntheticState& x) { x.brake = true; }, &AkfDiagnostics::gated_brake);
  gated("driveline open", [](SyntheticState& x) { x.engaged = false; x.brake = true; }, &AkfDiagnostics::gated_driveline);
  gated("clutch slip", [](SyntheticState& x) { x.clutch_slip = 0.1; }, &AkfDiagnostics::gated_clutch_slip);
  gated("wheel slip", [](SyntheticState& x) { x.wheel_slip = 0.1; }, &AkfDiagnostics::gated_wheel_slip);
  CHECK(est.diagnostics().filter_mass_kg == Approx(kMass).epsilon(0.005));
  // last, as the speed jumps (a step no force explains)
  gated("below min speed", [](SyntheticState& x) { x.v = 2.0; }, &AkfDiagnostics::gated_speed);
}

TEST_CASE("akf: never NaN or inf: standstill, constant signals, NaN frames, missing optional signals", "[akf]") {
  const NominalVehicle tractor = tractor_nominal();
  const auto check_sane = [](const Akf& est) {
    const Estimate e = est.estimate();
    CHECK(finite_or_nan_invalid(e.mass_kg));
    CHECK(std::isfinite(est.diagnostics().filter_mass_kg));
    CHECK(std::isfinite(est.diagnostics().filter_variance_kg2));
    CHECK(est.diagnostics().filter_variance_kg2 > 0.0);
  };
  SECTION("standstill, braked") {
    const SignalSet signals = full_signals();
    Akf est("akf", tractor, signals, AkfOptions{});
    SyntheticBus(tractor, signals, 30000.0).drive(est, 0.0, 60.0, [](double) {
      SyntheticState x;
      x.v = 0.0;
      x.brake = true;
      return x;
    });
    check_sane(est);
    CHECK(est.diagnostics().hits == 0);
    CHECK(std::isnan(est.estimate().mass_kg.value));
  }
  SECTION("constant signals: no excitation, no validity") {
    const SignalSet signals = full_signals();
    Akf est("akf", tractor, signals, AkfOptions{});
    SyntheticBus(tractor, signals, 20000.0).drive(est, 0.0, 120.0, [](double) { return SyntheticState{}; });
    check_sane(est);
    CHECK(est.diagnostics().hits > 5000);  // the gate is open: a cruise is no reason to stop
    CHECK(est.estimate().mass_kg.value == Approx(30000.0));  // but a = 0 carries nothing: θ̂ = θ(0)
    CHECK_FALSE(est.estimate().mass_kg.valid);               // √P is still ≈ √P(0)
  }
  SECTION("NaN torque frames restart the filters; the estimate holds") {
    const SignalSet signals = full_signals();
    Akf est("akf", tractor, signals, AkfOptions{});
    SyntheticBus bus(tractor, signals, 25000.0);
    bus.drive(est, 0.0, 200.0, excited);
    const double before = est.estimate().mass_kg.value;
    bus.drive(est, 200.0, 210.0, [](double t) {
      SyntheticState x = excited(t);
      x.torque_nan = std::fmod(t, 1.0) < 0.5;  // half of every second not available
      return x;
    });
    check_sane(est);
    CHECK(est.diagnostics().invalid_ticks > 0);
    CHECK(est.estimate().mass_kg.value == Approx(before).epsilon(0.01));
  }
  SECTION("without the optional signals: gear from the quantiser, clutch switch for the driveline") {
    const SignalSet signals = signals_without({bus_signal::kCurrentGear, bus_signal::kNominalFrictionTorque,
                                               bus_signal::kDrivelineEngaged, bus_signal::kFrontAxleSpeed,
                                               bus_signal::kRearLeftWheelRelativeSpeed,
                                               bus_signal::kRearRightWheelRelativeSpeed});
    Akf est("akf", tractor, signals, AkfOptions{});
    // without SPN 514 the friction is taken as 0: the bus's torque is then the net torque plus 6 %
    // of T_ref, so θ̂ is not the mass here; this is about staying finite and using the quantiser
    SyntheticBus(tractor, signals, 25000.0).drive(est, 0.0, 100.0, excited);
    check_sane(est);
    CHECK(est.diagnostics().quantised_gears > 4000);
    CHECK(est.diagnostics().hits > 1000);
  }
  SECTION("a silent bus after some driving: no ticks run, the estimate holds") {
    const SignalSet signals = full_signals();
    Akf est("akf", tractor, signals, AkfOptions{});
    SyntheticBus bus(tractor, signals, 25000.0);
    bus.drive(est, 0.0, 100.0, excited);
    const double before = est.estimate().mass_kg.value;
    est.update(500.0, bus.snapshot());  // frames stop for 400 s, then an update with nothing new
    check_sane(est);
    // the held values count for their freshness window (0.1 s) and then the ticks are invalid
    CHECK(est.estimate().mass_kg.value == Approx(before).epsilon(1e-4));
    CHECK(est.diagnostics().invalid_ticks > 19000);
  }
}

TEST_CASE("akf on the tractor, noise-free: the mass from the real plant, bus and decoder", "[akf][closed_loop]") {
  // The tractor at 40 t and 16 t through the heavy-duty UDDS on the level, rigid driveline, no
  // accessories, the trailer's tyres as the tractor's (textbook_tractor): the plant is akf's own
  // equation with the nominal η in it (use_driveline_efficiency = 1), no slope, and ideal sensors.
  // What is left between them, each predicted or bounded here:
  // - the friction signal (SPN 514, EEC3): 1 % steps of T_ref (±12.5 N·m) at 4 Hz, held while the
  //   engine speed moves on; its error against the engine's map at each hit's speed, propagated
  //   through the filter's own gains (ForceErrorResponse), is the prediction;
  // - SPN 513's own 1 % steps: a rounding error of the moment, σ = 25/√12 = 7.2 N·m per frame,
  //   independent between frames that move by a step or more; over the n ≈ 1.5e4 hits its mean
  //   is below 7.2/√(n/20) = 0.26 N·m (the low-pass holds 20 ticks): < 0.05 % of the mass here;
  // - the slope compensation on the level: a_g over each shift is within ±0.002 m/s² of 0 (the
  //   open interval's end ticks left out), a factor 1 ± 0.005 on each of some 25 segments of
  //   unequal length, ±0.1 % on the mean;
  // - the resampling: EEC1 and ETC1 frames fall up to one tick (20 ms) apart, F against a
  //   slightly later a, up to 0.15 % (m·δt·Σȧ·a/Σa² with the launches' ȧ ≈ 1 m/s³ at their start);
  // - the running mean's start from θ(0) = 30 t: left out with burn_in_s = 60 (C2: within a
  //   minute).
  // Tolerance: prediction ± 0.3 %, the three together. Measured: +0.12 % against +0.22 %
  // predicted at 40 t, +0.62 % against +0.76 % at 16 t; without the friction signal's error the
  // 16 t run would be a 0.6 % miss with no explanation.
  const test::TempDir dir;
  for (const double payload : {24000.0, 0.0}) {
    TractorRun run;
    run.payload_kg = payload;
    run.estimators = "[[estimator]]\ntype = \"akf\"\nname = \"akf_eta\"\nuse_driveline_efficiency = 1\nburn_in_s = 60\n";
    double mass = 0.0;
    const std::vector<AkfRecord> rec = run_akf(tractor_scenario(dir, run), &mass);
    const AkfRecord& r = rec[0];
    const double error = r.estimate.mass_kg.value / mass - 1.0;
    const double predicted = r.shift_kg(r.friction) / mass;
    INFO("true mass " << mass << " kg: error " << 100.0 * error << " %, predicted from the friction signal "
                      << 100.0 * predicted << " %; filter state " << r.diagnostics.filter_mass_kg << " kg; hits "
                      << r.diagnostics.hits << ", slope corrections " << r.diagnostics.slope_corrections);
    CHECK(r.estimate.mass_kg.valid);
    CHECK(std::abs(error - predicted) < 0.003);
    CHECK(std::abs(r.diagnostics.filter_mass_kg / mass - 1.0 - predicted) < 0.01);  // the state: its own 27 s memory
    CHECK(r.diagnostics.wheel_radius_m == Approx(0.49).epsilon(1e-3));  // the calibration's radius (ideal speed signal)
    CHECK(r.diagnostics.p_losses == 0);
    WARN("akf noise-free tractor " << mass << " kg: error " << 100.0 * error << " %, predicted " << 100.0 * predicted << " %");
  }
}

TEST_CASE("akf: without the driveline efficiency it is biased high, as the thesis's three trucks were", "[akf][closed_loop]") {
  // [Eriksson 2009] eq. 4.11 has no efficiency, and all three of its reported estimates are high
  // (+3.6 %, +10.9 %, +7.5 %; the extraction's C7). The option that leaves η out is the thesis's
  // model itself (the default), so its bias can be set against the same run with η in: the only
  // difference is the drive force, F/η on every hit with positive torque and F·η with negative.
  // (A scenario with a wrong nominal η would move the plant instead, mixing the bias with its
  // other effects; the option isolates the mechanism.) Prediction: the excess F_lossless − F_η
  // propagated through the filter's own gains (ForceErrorResponse; the hits are the same for both,
  // η gates nothing). In the least-squares view it is Σ (F_lossless − F_η)·a / Σ a·(a + g·C_r),
  // more than m·(1/η − 1) where the rotating masses and the drag are large against m·a (the
  // excess F·(1/η − 1) carries them too). The tractor's η_g·η_0 is 0.926-0.946 (1/η − 1 =
  // 5.7-8.0 %). The slope compensation is off in both (eq. 6.1's factors would differ between
  // the two by the bias itself): the propagation is then exact, the tolerance 0.1 % of the
  // difference for floating point (measured: equal to 6 digits).
  const test::TempDir dir;
  for (const double payload : {24000.0, 0.0}) {
    TractorRun run;
    run.payload_kg = payload;
    run.estimators = "[[estimator]]\ntype = \"akf\"\nname = \"akf\"\nburn_in_s = 60\nslope_constant_s2pm = 0\n"
                     "[[estimator]]\ntype = \"akf\"\nname = \"akf_eta\"\nuse_driveline_efficiency = 1\nburn_in_s = 60\nslope_constant_s2pm = 0\n";
    double mass = 0.0;
    const std::vector<AkfRecord> rec = run_akf(tractor_scenario(dir, run), &mass);
    const double lossless = rec[0].estimate.mass_kg.value, with_eta = rec[1].estimate.mass_kg.value;
    const double predicted = rec[1].shift_kg(rec[1].excess);
    INFO("true " << mass << " kg: lossless " << lossless << " kg (" << 100.0 * (lossless / mass - 1.0) << " %), with η "
                 << with_eta << " kg; difference " << lossless - with_eta << " kg, predicted " << predicted << " kg");
    CHECK(rec[0].diagnostics.hits == rec[1].diagnostics.hits);
    CHECK(lossless / mass - 1.0 > 0.05);                       // biased high: more than the smallest 1/η − 1
    CHECK(lossless - with_eta == Approx(predicted).epsilon(0.001));
    WARN("akf lossless bias, tractor " << mass << " kg: " << 100.0 * (lossless / mass - 1.0) << " % (with η "
         << 100.0 * (with_eta / mass - 1.0) << " %), difference " << lossless - with_eta << " kg, predicted " << predicted);
  }
}

TEST_CASE("akf on a grade: the slope is the largest disturbance, and eq. 6.1 takes part of it out", "[akf][closed_loop]") {
  // The thesis leaves F_slope out of the filter (§6.2) and corrects the mean afterwards (§6.3,
  // eq. 6.1); "the biggest source of disturbance is the road slope" (the extraction's C10). On the
  // 40 t tractor's textbook run on 2 %: without the compensation the slope force m·g·sin α is a
  // constant force error, propagated exactly through the filter's gains (ForceErrorResponse) on
  // top of the level's friction-signal error (the noise-free test's prediction; tolerance 0.5 %:
  // that test's 0.3 % and the grade's change of the drive). With it (c = 2.5 s²/m, the
  // default) the error must be smaller, and still large: one c fits one mean acceleration, and
  // only the segments a shift closes within slope_max_gap_s are corrected (C3: better than 5 % is
  // not reachable without the slope).
  const test::TempDir dir;
  TractorRun run;
  run.grade_pct = 2.0;
  run.estimators = "[[estimator]]\ntype = \"akf\"\nname = \"plain\"\nuse_driveline_efficiency = 1\nburn_in_s = 60\nslope_constant_s2pm = 0\n"
                   "[[estimator]]\ntype = \"akf\"\nname = \"compensated\"\nuse_driveline_efficiency = 1\nburn_in_s = 60\n";
  const double mass = 40000.0;
  const double slope_n = mass * kGravity * std::sin(std::atan(0.02));
  double true_mass = 0.0;
  const std::vector<AkfRecord> rec = run_akf(tractor_scenario(dir, run), &true_mass, slope_n);
  REQUIRE(true_mass == mass);
  const double plain = rec[0].estimate.mass_kg.value / mass - 1.0;
  const double compensated = rec[1].estimate.mass_kg.value / mass - 1.0;
  const double predicted = (rec[0].shift_kg(rec[0].slope) + rec[0].shift_kg(rec[0].friction)) / mass;
  INFO("uncompensated " << 100.0 * plain << " % (predicted " << 100.0 * predicted << " %), compensated " << 100.0 * compensated
                        << " % (" << rec[1].diagnostics.slope_corrections << " segments corrected)");
  CHECK(std::abs(plain - predicted) < 0.005);
  CHECK(std::abs(compensated) < 0.8 * std::abs(plain));
  CHECK(compensated > 0.05);  // far from the slope oracle
  CHECK(rec[1].diagnostics.slope_corrections > 10);
  WARN("akf on 2 %, tractor 40 t: uncompensated " << 100.0 * plain << " % (predicted " << 100.0 * predicted
       << " %), compensated " << 100.0 * compensated << " %");
}

/// What the production sensors do to akf, hit by hit, for the noise test: the linear weights c_j of
/// each hit's force in the output (Δm̂ = Σ c_j·ΔF_f,j, from the filter's gains), and the mean shift
/// of the deterministic errors propagated as in ForceErrorResponse.
struct ProductionRecord {
  AkfDiagnostics diagnostics;
  Estimate estimate;
  std::uint64_t seen_ticks = 0, seen_hits = 0, mean_hits = 0;
  ForceErrorResponse torque_scale;  // SPN 513 reads 3 % high and SPN 514 5 % high (and +1 % each: no net)
  ForceErrorResponse radius;        // r̂_w learns the speed signal's +1 % scale
  ForceErrorResponse eiv;           // the speed noise in the regressor and, through m_rot, in the force
  std::vector<double> gain, rho, t_s, newtons_per_nm;  // per hit: K, 1 − K·(a + g·C_r), time, i·η/r̂
  std::vector<bool> in_mean;
  double mean_shift_kg(const ForceErrorResponse& r) const { return r.sum_kg / static_cast<double>(mean_hits); }
  /// c_j of each hit: Δθ_mean = (1/N)·Σ_{k ∈ mean} Δθ_k, Δθ_k = ρ_k·Δθ_{k−1} + K_k·ΔF_k.
  std::vector<double> weights() const {
    const std::size_t n = gain.size();
    std::vector<double> c(n);
    double g = 0.0;  // G_j = [j ∈ mean] + ρ_{j+1}·G_{j+1}
    for (std::size_t j = n; j-- > 0;) {
      g = (in_mean[j] ? 1.0 : 0.0) + (j + 1 < n ? rho[j + 1] * g : 0.0);
      c[j] = gain[j] * g / static_cast<double>(mean_hits);
    }
    return c;
  }
};

TEST_CASE("akf with the production sensors: the error within the band their errors predict", "[akf][closed_loop]") {
  // The noise-free 40 t tractor run of the recovery test, once with `ideal` and once with
  // `production` sensors (can/sensors.cpp): d = m̂_production/m̂_ideal − 1 removes what both share.
  // The production preset's errors and what each does, propagated through the production run's own
  // filter gains (c_j: the weight of hit j's force in the output):
  // 1. torque: SPN 513 = 1.03·(T_net + T_f) + 0.01·T_ref, SPN 514 = 1.05·T_f + 0.01·T_ref, so the
  //    net torque reads 1.03·T_net − 0.02·T_f: ΔF = (0.03·T_net − 0.02·T_f)·i·η/r̂ on every tick,
  //    through the low-pass (T_f from the engine's map at the bus's engine speed);
  // 2. the wheel speed's +1 % scale: the radius filter learns r̂ = 1.01·r (ε = r̂/r − 1). Then
  //    a reads (1 + ε)·a, F_drive (1 − ε)·F, m_rot (1 − 2ε), F_air (1 + 2ε): to first order the
  //    regression F_tot = θ·a sees ΔF = −ε·(2·m·a + m·g·C_r + 3·F_air) at each hit;
  // 3. the output shaft's noise (σ 1 rpm at 100 Hz, two frames a tick: σ_v = 0.0134 m/s) in the
  //    regressor, errors in variables: a = LP[Δv/h] carries noise n of variance
  //    σ_n² = σ_v²/h²·2α²/(2 − α) = 1.15e-3 (m/s²)², which the force side carries too, through
  //    m_rot. The innovation is (m − θ̂)·a − (m + m_rot)·n and the gain K = P·(a + n)/R, so on
  //    average each hit adds −P·(m + m_rot)·σ_n²/R to θ̂ (the gain's own noise times the
  //    innovation's), propagated as the rest; in cruise (a ≈ 0) that keeps pulling while nothing
  //    pulls back, which is why the least-squares form −σ_n²·Σ(1 + m_rot/m)/Σa² (−1.2 %)
  //    understates it;
  // 4. random: SPN 513's noise σ_T = 1 % of T_ref per EEC1 frame (one a tick), white, through the
  //    low-pass (DC gain 1): var = Σ c_j²·(σ_T·i_j·η_j/r̂)²; and its drift, a random walk of
  //    q = 0.05 %/√s of T_ref: var = q²·T_ref²·Σ_k (t_k − t_{k−1})·(Σ_{j ≥ k} c_j·i_j·η_j/r̂)².
  // Latencies (torque 20 ms, shaft 10 ms) and the rest are second order; the model's own
  // approximations (first order in the errors, the least-squares form of 3) allowed for as in the
  // recovery test: 0.3 %. Band: |d − Σ shifts| ≤ 4σ + 0.3 %.
  const test::TempDir dir;
  TractorRun run;
  run.estimators = "[[estimator]]\ntype = \"akf\"\nname = \"akf_eta\"\nuse_driveline_efficiency = 1\nburn_in_s = 60\n";
  double mass = 0.0;
  const double ideal = run_akf(tractor_scenario(dir, run), &mass)[0].estimate.mass_kg.value;

  run.sensors = "production";
  const ScenarioSpec scenario = tractor_scenario(dir, run);
  const NominalVehicle nominal = nominal_vehicle(scenario.vehicle);
  const SignalSet& bus = message_catalog(scenario.vehicle.catalog).signals();
  const std::size_t engine_speed = bus.find(bus_signal::kEngineSpeed);
  const std::unique_ptr<PrimeMover> engine = make_prime_mover(scenario.vehicle.params.driveline.prime_mover);
  const SensorModel& torque_model = scenario.sensors.model(SensorQuantity::kActualEngineTorque);
  const SensorModel& friction_model = scenario.sensors.model(SensorQuantity::kNominalFrictionTorque);
  const SensorModel& shaft_model = scenario.sensors.model(SensorQuantity::kOutputShaftSpeed);
  REQUIRE(torque_model.scale_error == 0.03);  // the preset this derivation is about
  REQUIRE(friction_model.scale_error == 0.05);
  REQUIRE(torque_model.bias == friction_model.bias);
  REQUIRE(scenario.sensors.model(SensorQuantity::kWheelSpeed).scale_error == 0.01);
  const double h = 0.02, alpha = AkfOptions{}.lowpass_alpha;
  const double sigma_v = shaft_model.sigma / std::sqrt(2.0) * nominal.wheel_radius_m / nominal.final_drive_ratio;
  const double var_n = sigma_v * sigma_v / (h * h) * 2.0 * alpha * alpha / (2.0 - alpha);
  ProductionRecord rec;
  RunSinks sinks;
  sinks.after_update = [&](std::size_t, const Estimator& estimator, const SignalSnapshot& snapshot) {
    const auto& akf = dynamic_cast<const Akf&>(estimator);
    const AkfDiagnostics& d = akf.diagnostics();
    const AkfOptions& o = akf.options();
    const double per_nm = d.engaged ? nominal.overall_ratio(d.gear) / d.wheel_radius_m * d.efficiency_applied : 0.0;
    if (d.ticks != rec.seen_ticks) {
      rec.seen_ticks = d.ticks;
      const double friction_nm = engine->internal_loss_torque_nm(snapshot.value(engine_speed), 0.0);
      const double measured_nm = d.lossless_drive_force_n * d.wheel_radius_m / (d.gear > 0 ? nominal.overall_ratio(d.gear) : 1.0);
      const double true_net_nm = (measured_nm + (friction_model.scale_error - torque_model.scale_error) * friction_nm) /
                                 (1.0 + torque_model.scale_error);
      const double error_nm = torque_model.scale_error * true_net_nm +
                              (torque_model.scale_error - friction_model.scale_error) * friction_nm;
      rec.torque_scale.on_tick(o.lowpass_alpha, d.engaged ? error_nm * per_nm : 0.0);
    }
    if (d.hits != rec.seen_hits) {
      rec.seen_hits = d.hits;
      const bool in_mean = static_cast<double>(d.hits) > std::round(o.burn_in_s / o.sample_period_s);
      if (in_mean) ++rec.mean_hits;
      const double a = d.accel_mps2;
      const double gain = d.filter_variance_kg2 * a / o.measurement_noise_n2;
      const double regressor = a + kGravity * nominal.rolling_resistance_coeff;
      rec.torque_scale.on_hit(gain, regressor, in_mean);
      const double eps = d.wheel_radius_m / nominal.wheel_radius_m - 1.0;
      const double air = 0.5 * nominal.air_density_kgpm3 * nominal.drag_area_m2 * d.speed_mps * d.speed_mps;
      rec.radius.filtered_n = -eps * (2.0 * mass * a + mass * kGravity * nominal.rolling_resistance_coeff + 3.0 * air);
      rec.radius.on_hit(gain, regressor, in_mean);
      rec.gain.push_back(gain);
      rec.rho.push_back(1.0 - gain * regressor);
      rec.t_s.push_back(snapshot.get(engine_speed).t_s);
      rec.newtons_per_nm.push_back(per_nm);
      rec.in_mean.push_back(in_mean);
      const double ratio = nominal.overall_ratio(d.gear);
      const double m_rot = ((nominal.prime_mover_inertia_kgm2 + nominal.gearbox_inertia_kgm2) * ratio * ratio +
                            nominal.wheel_inertia_kgm2) / (d.wheel_radius_m * d.wheel_radius_m);
      rec.eiv.step(1.0 - gain * regressor, -d.filter_variance_kg2 * (mass + m_rot) * var_n / o.measurement_noise_n2, in_mean);
    }
    rec.diagnostics = d;
    rec.estimate = akf.estimate();
  };
  REQUIRE(run_closed_loop(scenario, sinks).ok);

  const double shift_torque = rec.mean_shift_kg(rec.torque_scale) / mass;
  const double shift_radius = rec.mean_shift_kg(rec.radius) / mass;
  const double shift_eiv = rec.mean_shift_kg(rec.eiv) / mass;
  const std::vector<double> c = rec.weights();
  const double t_ref = nominal.reference_torque_nm;
  double var_noise = 0.0, var_drift = 0.0, tail = 0.0;
  for (std::size_t j = c.size(); j-- > 0;) {
    const double u = c[j] * rec.newtons_per_nm[j];
    var_noise += u * u * std::pow(torque_model.sigma * t_ref, 2);
    tail += u;
    const double dt = j > 0 ? rec.t_s[j] - rec.t_s[j - 1] : rec.t_s[j];
    var_drift += dt * tail * tail;
  }
  var_drift *= std::pow(torque_model.drift_per_sqrt_s * t_ref, 2);
  const double sigma = std::sqrt(var_noise + var_drift) / mass;
  const double predicted = shift_torque + shift_radius + shift_eiv;
  const double d = rec.estimate.mass_kg.value / ideal - 1.0;
  INFO("ideal " << ideal << " kg, production " << rec.estimate.mass_kg.value << " kg: d = " << 100.0 * d << " %");
  INFO("predicted: torque " << 100.0 * shift_torque << " %, radius " << 100.0 * shift_radius << " % (r̂ = "
       << rec.diagnostics.wheel_radius_m << " m), errors in variables " << 100.0 * shift_eiv << " %: "
       << 100.0 * predicted << " %; σ " << 100.0 * sigma << " % (noise " << 100.0 * std::sqrt(var_noise) / mass
       << " %, drift " << 100.0 * std::sqrt(var_drift) / mass << " %)");
  CHECK(rec.estimate.mass_kg.valid);
  CHECK(rec.diagnostics.wheel_radius_m == Approx(1.01 * nominal.wheel_radius_m).epsilon(1e-3));
  CHECK(std::abs(d - predicted) <= 4.0 * sigma + 0.003);
  CHECK(sigma < 0.02);  // the band means something
  WARN("akf production 40 t: d = " << 100.0 * d << " %, predicted " << 100.0 * predicted << " % ± " << 100.0 * sigma
       << " % (torque " << 100.0 * shift_torque << ", radius " << 100.0 * shift_radius << ", eiv " << 100.0 * shift_eiv << ")");
}

}  // namespace wb
