// telematics_zscore ([RTME 2023] step 1): the z-score selection on the paper's Table 6, the gates of
// Tables 4 and 5 and the force-balance inversion against a hand calculation on a synthetic bus,
// robustness, and the whole method on the real plant through the real bus (noise-free, production).

#include "estimators/telematics_zscore.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "can/message_catalog.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "estimators/estimator_registry.hpp"
#include "scenarios/closed_loop_runner.hpp"
#include "scenarios/scenario_loader.hpp"
#include "tests/estimators/truck_signal_simulator.hpp"
#include "tests/support/temp_dir.hpp"

namespace wb {
namespace {

using Catch::Matchers::Contains;

// ---------------------------------------------------------------------------------------------
// Table 6 of [RTME 2023]: trip T25252's five estimated masses [t]. μ = 11.9, σ = 0.7441 as printed
// (the sample standard deviation; 0.7450 recomputed), z = −0.671, −0.805, 1.342, −0.671, 0.805.

TEST_CASE("z-score selection reproduces the paper's Table 6 and picks the sample nearest the mean",
          "[telematics_zscore]") {
  ZScoreSelection trip(50);
  for (const double x : {11.4, 11.3, 12.9, 11.4, 12.5}) REQUIRE(trip.add(x));
  const ZScoreSelection::Result r = trip.select(TripSelection::kNearestMean);
  CHECK(r.mean_kg == Approx(11.9).epsilon(1e-12));
  CHECK(r.std_kg == Approx(0.74498).epsilon(1e-4));
  CHECK(r.index == 0);  // 11.4, first of the two with z = −0.671
  CHECK(r.mass_kg == 11.4);
  CHECK(r.z == Approx(-0.671).margin(0.001));
  CHECK((12.9 - r.mean_kg) / r.std_kg == Approx(1.3423).margin(0.001));  // the table's largest z
  CHECK(r.variance_kg2 == Approx(r.std_kg * r.std_kg));
  CHECK(trip.select(TripSelection::kMean).mass_kg == Approx(11.9));
  CHECK(trip.select(TripSelection::kMedian).mass_kg == 11.4);
  // 50 at most ([RTME 2023] §2.2.5)
  ZScoreSelection small(2);
  CHECK(small.add(1.0));
  CHECK(small.add(2.0));
  CHECK_FALSE(small.add(3.0));
  CHECK(small.select(TripSelection::kMedian).mass_kg == 1.5);
  ZScoreSelection one(5);
  one.add(7.0);
  CHECK(one.select(TripSelection::kNearestMean).z == 0.0);  // σ undefined for one sample: no NaN
}

// ---------------------------------------------------------------------------------------------
// A synthetic J1939+GNSS bus in steady cruise: every value set exactly (no codec), so the mass of
// each row follows from eq. 14 by hand.

const NominalVehicle& truck() {
  static const NominalVehicle v = test::truck_4x2_19t();
  return v;
}

/// One second of steady driving as the bus reports it.
struct Cruise {
  double mass_kg = 18500.0;
  double speed_kmh = 60.0;
  double grade = 0.0075;      // rise/run
  int gear = 6;
  double friction = 0.08;     // SPN 514 [fraction]
  double brake = 0.0, clutch = 0.0;
  double engine_rpm = -1.0;   // < 0: from the speed and the gear
  double torque = -1.0;       // < 0: what the force balance needs for mass_kg
  bool gnss = true;           // the receiver sends a new fix
  bool nan_torque = false;
};

/// Feeds a TelematicsZscore a bus at 10 ms ticks: CCVS1, EEC1, ETC2, EEC3 every 100 ms, the GNSS
/// fix every 1 s at 0.5 s into the second, the altitude rising by grade·distance.
class SyntheticBus {
 public:
  explicit SyntheticBus(const SignalSet& set) : set_(set), snapshot_(set.size()) {}

  /// Drives `seconds` of `c`, calling est.update after every 10 ms tick.
  void drive(Estimator& est, const Cruise& c, double seconds) {
    const double v = c.speed_kmh * kKmhToMps;
    const double ratio = truck().overall_ratio(std::max(1, c.gear)) / truck().wheel_radius_m;  // neutral: as 1st
    const double engine = c.engine_rpm >= 0.0 ? c.engine_rpm * kRpmToRadPerS : v * ratio;
    const double theta = std::atan(c.grade);
    const double force = c.mass_kg * kGravity * (truck().rolling_resistance_coeff * std::cos(theta) + std::sin(theta)) +
                         0.5 * truck().air_density_kgpm3 * truck().drag_area_m2 * v * v;
    const double r_eff = engine / std::max(v, 1e-9);
    const double net = force / (r_eff * truck().driveline_efficiency(std::max(1, std::min(c.gear, 6))));
    const double torque = c.torque >= 0.0 ? c.torque : net / truck().reference_torque_nm + c.friction;
    const auto ticks = static_cast<long>(std::lround(seconds * 100.0));
    for (long k = 0; k < ticks; ++k) {
      ++tick_;
      const double t = static_cast<double>(tick_) * 0.01;
      if (tick_ % 10 == 0) {
        set(bus_signal::kWheelSpeed, v, t);
        set(bus_signal::kEngineSpeed, engine, t);
        set(bus_signal::kActualEngineTorque, c.nan_torque ? std::nan("") : torque, t);
        set(bus_signal::kNominalFrictionTorque, c.friction, t);
        set(bus_signal::kCurrentGear, c.gear, t);
        set(bus_signal::kBrakeSwitch, c.brake, t);
        set(bus_signal::kClutchSwitch, c.clutch, t);
      }
      distance_m_ += v * 0.01;
      altitude_m_ += c.grade * v * 0.01;
      if (tick_ % 100 == 50 && c.gnss) {
        set(bus_signal::kGnssAltitude, altitude_m_, t);
        set(bus_signal::kGnssLatitude, 48.0, t);
        // east along the parallel of 48°: the haversine distance is the travelled one to < 1e-9
        set(bus_signal::kGnssLongitude, 11.0 + distance_m_ / (kEarthRadiusM * std::cos(48.0 * kDegToRad)) / kDegToRad, t);
      }
      est.update(t, snapshot_);
      const Estimate e = est.estimate();
      REQUIRE_FALSE(std::isinf(e.mass_kg.value));
      if (e.mass_kg.valid) REQUIRE(std::isfinite(e.mass_kg.value));
    }
  }

 private:
  void set(SignalName s, double value, double t) {
    const std::size_t i = set_.find(s);
    if (i != SignalSet::kAbsent) snapshot_.set(i, value, t);
  }
  const SignalSet& set_;
  SignalSnapshot snapshot_;
  long tick_ = 0;
  double distance_m_ = 0.0, altitude_m_ = 100.0;
};

const SignalSet& gnss_bus() { return message_catalog("j1939_truck_gnss").signals(); }

std::unique_ptr<TelematicsZscore> make(const SignalSet& signals = gnss_bus(), TelematicsZscoreOptions o = {}) {
  return std::make_unique<TelematicsZscore>("tz", truck(), signals, o);
}

TEST_CASE("telematics_zscore inverts the force balance exactly on steady synthetic rows", "[telematics_zscore]") {
  auto est = make();
  SyntheticBus bus(gnss_bus());
  Cruise c;
  bus.drive(*est, c, 3.0);
  CHECK_FALSE(est->estimate().mass_kg.valid);
  bus.drive(*est, c, 4.0);  // rows 1..7: 5 samples by now (the first row has no predecessor)
  REQUIRE(est->diagnostics().trip_samples >= 5);
  REQUIRE(est->estimate().mass_kg.valid);
  // hand calculation: a = 0, so m = (T_net·R·η − F_aero)/(g·(C_r·cos θ + sin θ)) = the scripted mass
  CHECK(est->estimate().mass_kg.value == Approx(18500.0).epsilon(1e-6));
  CHECK(est->diagnostics().last_grade == Approx(0.0075).epsilon(1e-6));
  CHECK(est->estimate().mass_kg.variance == Approx(0.0).margin(1e-3));
  CHECK(std::isnan(est->estimate().grade_rad.value));
  CHECK_FALSE(est->estimate().grade_rad.valid);
  // at most 50 samples are kept
  bus.drive(*est, c, 80.0);
  CHECK(est->trip().size() == 50);
}

TEST_CASE("telematics_zscore gates switch off where Tables 4 and 5 say", "[telematics_zscore]") {
  struct Case {
    const char* what;
    std::function<void(Cruise&)> change;
    RowVerdict verdict;
  };
  const Case cases[] = {
      {"clutch pressed", [](Cruise& c) { c.clutch = 1.0; }, RowVerdict::kClutch},
      {"brake pressed", [](Cruise& c) { c.brake = 1.0; }, RowVerdict::kBrake},
      {"downhill: a negative altitude step", [](Cruise& c) { c.grade = -0.005; }, RowVerdict::kAltitudeStep},
      {"39 km/h", [](Cruise& c) { c.speed_kmh = 39.0; }, RowVerdict::kSpeed},
      {"76 km/h", [](Cruise& c) { c.speed_kmh = 76.0; }, RowVerdict::kSpeed},
      {"grade 1.6 %", [](Cruise& c) { c.grade = 0.016; }, RowVerdict::kGrade},
      {"1200 rpm (the gate is > 1200)", [](Cruise& c) { c.engine_rpm = 1200.0; }, RowVerdict::kEngineSpeed},
      {"torque 39 %", [](Cruise& c) { c.torque = 0.39; }, RowVerdict::kTorque},
      {"torque 91 %", [](Cruise& c) { c.torque = 0.91; }, RowVerdict::kTorque},
      {"neutral", [](Cruise& c) { c.gear = 0; }, RowVerdict::kGearChange},
  };
  for (const Case& k : cases) {
    INFO(k.what);
    auto est = make();
    SyntheticBus bus(gnss_bus());
    Cruise c;
    k.change(c);
    bus.drive(*est, c, 30.0);
    CHECK(est->diagnostics().count(RowVerdict::kSample) == 0);
    CHECK(est->diagnostics().count(k.verdict) >= 28);
    CHECK_FALSE(est->estimate().mass_kg.valid);
    CHECK(std::isnan(est->estimate().mass_kg.value));
  }
  SECTION("the edges pass: 40 and 75 km/h, grade 0 and 1.5 %, torque 40 and 90 %") {
    // (each with a load and gear that keep the other gates open: 40 km/h laden in 4th on 0.75 % needs 38 %)
    for (const auto& change : std::initializer_list<std::function<void(Cruise&)>>{
             [](Cruise& c) { c.speed_kmh = 40.0; c.gear = 4; c.grade = 0.012; }, [](Cruise& c) { c.speed_kmh = 75.0; },
             [](Cruise& c) { c.grade = 0.0; }, [](Cruise& c) { c.grade = 0.0149; c.mass_kg = 14000.0; },
             [](Cruise& c) { c.torque = 0.40; }, [](Cruise& c) { c.torque = 0.90; }}) {
      auto est = make();
      SyntheticBus bus(gnss_bus());
      Cruise c;
      change(c);
      bus.drive(*est, c, 10.0);
      CHECK(est->diagnostics().count(RowVerdict::kSample) >= 8);
      CHECK(est->estimate().mass_kg.valid);
    }
  }
  SECTION("a gear change rejects the row of the change only") {
    auto est = make();
    SyntheticBus bus(gnss_bus());
    Cruise c;
    c.gear = 5;
    c.speed_kmh = 50.0;
    bus.drive(*est, c, 5.0);
    const auto before = est->diagnostics().count(RowVerdict::kSample);
    c.gear = 6;
    c.speed_kmh = 60.0;
    bus.drive(*est, c, 5.0);
    CHECK(est->diagnostics().count(RowVerdict::kGearChange) == 1);
    CHECK(est->diagnostics().count(RowVerdict::kSample) == before + 4);
  }
}

TEST_CASE("telematics_zscore never gives NaN or inf: standstill, stale GNSS, NaN frames, missing signals",
          "[telematics_zscore]") {
  SECTION("standstill and idle") {
    auto est = make();
    SyntheticBus bus(gnss_bus());
    Cruise c;
    c.speed_kmh = 0.0;
    c.engine_rpm = 600.0;
    c.torque = 0.1;
    bus.drive(*est, c, 60.0);
    CHECK(est->diagnostics().count(RowVerdict::kSample) == 0);
    CHECK_FALSE(est->estimate().mass_kg.valid);
  }
  SECTION("a receiver that stops sending: constant GNSS values are no grade") {
    auto est = make();
    SyntheticBus bus(gnss_bus());
    Cruise c;
    bus.drive(*est, c, 10.0);
    const auto samples = est->diagnostics().count(RowVerdict::kSample);
    c.gnss = false;
    bus.drive(*est, c, 30.0);
    CHECK(est->diagnostics().count(RowVerdict::kSample) == samples);
    CHECK(est->diagnostics().count(RowVerdict::kNoData) >= 29);
    CHECK(est->estimate().mass_kg.value == Approx(18500.0).epsilon(1e-6));  // held
  }
  SECTION("NaN torque frames, then recovery") {
    auto est = make();
    SyntheticBus bus(gnss_bus());
    Cruise c;
    c.nan_torque = true;
    bus.drive(*est, c, 20.0);
    CHECK(est->diagnostics().count(RowVerdict::kSample) == 0);
    CHECK(std::isnan(est->estimate().mass_kg.value));
    c.nan_torque = false;
    bus.drive(*est, c, 10.0);
    CHECK(est->estimate().mass_kg.valid);
    CHECK(est->estimate().mass_kg.value == Approx(18500.0).epsilon(1e-6));
  }
  SECTION("without the optional signals (friction, switches, reference torque) it runs; without GNSS it is refused") {
    SignalSet bare;
    for (const SignalName s : {bus_signal::kWheelSpeed, bus_signal::kEngineSpeed, bus_signal::kActualEngineTorque,
                               bus_signal::kCurrentGear, bus_signal::kGnssAltitude, bus_signal::kGnssLatitude,
                               bus_signal::kGnssLongitude}) {
      bare.add(s);
    }
    auto est = make(bare);
    SyntheticBus bus(bare);
    Cruise c;
    c.friction = 0.0;  // not on this bus: read as 0, so the scripted torque carries none
    bus.drive(*est, c, 10.0);
    CHECK(est->estimate().mass_kg.valid);
    CHECK(est->estimate().mass_kg.value == Approx(18500.0).epsilon(1e-6));
    const SignalSet& no_gnss = message_catalog("j1939_truck").signals();
    CHECK_THROWS_WITH(make_estimator("telematics_zscore", "tz", EstimatorParameters{}, truck(), no_gnss),
                      Contains("gnss_altitude"));
  }
  SECTION("options out of their domain are refused by name") {
    TelematicsZscoreOptions o;
    o.max_speed_mps = 5.0;
    CHECK_THROWS_AS(make(gnss_bus(), o), InputError);
    o = {};
    o.max_samples = 3;
    CHECK_THROWS_WITH(make(gnss_bus(), o), Contains("max_samples"));
  }
}

TEST_CASE("telematics_zscore: a long standstill ends the trip; the next trip finds the new mass", "[telematics_zscore]") {
  auto est = make();
  SyntheticBus bus(gnss_bus());
  Cruise laden;
  bus.drive(*est, laden, 20.0);
  REQUIRE(est->estimate().mass_kg.value == Approx(18500.0).epsilon(1e-6));
  Cruise stop;
  stop.speed_kmh = 0.0;
  stop.engine_rpm = 600.0;
  stop.torque = 0.1;
  bus.drive(*est, stop, 299.0);
  CHECK(est->estimate().mass_kg.valid);  // not yet: a traffic stop does not end a trip
  bus.drive(*est, stop, 2.0);
  CHECK_FALSE(est->estimate().mass_kg.valid);  // 300 s: unloading
  CHECK(est->diagnostics().trips == 2);
  CHECK(est->estimate().mass_kg.value == Approx(18500.0).epsilon(1e-6));  // held, not valid
  Cruise empty;
  empty.mass_kg = 7500.0;
  empty.gear = 5;  // less torque: 5th keeps it above the 40 % gate
  empty.grade = 0.014;  // 41 % torque
  bus.drive(*est, empty, 20.0);
  CHECK(est->estimate().mass_kg.valid);
  CHECK(est->estimate().mass_kg.value == Approx(7500.0).epsilon(1e-6));
}

// ---------------------------------------------------------------------------------------------
// The real plant through the real bus.

/// A cruise at 60 km/h for 15 minutes on a constant grade of 0.75 % with the GNSS receiver: in 6th
/// gear (1350 rpm) at about 71 % torque, laden (18.5 t), inside every gate of Tables 4 and 5. At
/// 60 km/h the truck climbs 0.125 m per second, exactly one step of SPN 580, so the altitude's
/// quantisation adds no grade error. The accessories are off: they load the engine in the plant,
/// and no bus signal carries them (a mismatch the method cannot see; not the subject here).
std::string cruise_scenario(const std::string& sensors) {
  return "[scenario]\nname = \"tz\"\nvehicle = \"" + test::library_dir() +
         "/vehicles/truck_4x2_19t.toml\"\ncatalog = \"j1939_truck_gnss\"\ntick_s = 0.01\nseed = SEED\n\n"
         "[truth]\npayload_kg = 11000\naccessory_scale = 0\n\n"
         "[road]\ngrade_pct = 0.75\nstart_latitude_deg = 48.137\nstart_longitude_deg = 11.575\nheading_deg = 90\n\n"
         "[driver]\ncycle = \"cycle.csv\"\n\n[sensors]\n" + sensors + "\n\n"
         "[[estimator]]\ntype = \"telematics_zscore\"\n\n[[estimator]]\ntype = \"telematics_zscore\"\nname = \"tz_mean\"\nselection = 1\n\n"
         "[metrics]\nscore_after_s = 300\n";
}

/// Final mass errors [%] of the two estimators (nearest-mean, mean) on `sensors` with `seed`.
std::array<double, 2> cruise_errors(const std::string& sensors, int seed) {
  test::TempDir dir;
  dir.write("cycle.csv", "t_s,speed_kmh\n0,0\n5,0\n65,60\n900,60\n");
  std::string text = cruise_scenario(sensors);
  text.replace(text.find("SEED"), 4, std::to_string(seed));
  const RunResult r = run_closed_loop(load_scenario(dir.write("tz.toml", text)));
  REQUIRE(r.ok);
  REQUIRE(r.metrics.size() == 2);
  return {r.metrics[0].final_mass_error_pct, r.metrics[1].final_mass_error_pct};
}

TEST_CASE("telematics_zscore recovers the mass of a noise-free cruise on the real plant", "[telematics_zscore]") {
  // Tolerance, from what the ideal bus still does to the method:
  //   SPN 513 and 514 are whole percent: each ±0.5 % of 700 N·m = ±3.5 N·m on T_net ≈ 440 N·m, and
  //   in steady cruise the rounding hardly dithers: up to ±1.6 % together, as a bias;
  //   SPN 84 is 1/256 km/h: a over 1 s ±0.0011 m/s² against g·(C_r + α) = 0.137 m/s²: ±0.8 %;
  //   the wheel-based speed carries the tyres' slip (≈ 0.3 %): aero +0.6 % of 875 N of 3.4 kN: +0.15 %;
  //   the altitude climbs one SPN 580 step per row: no grade quantisation.
  // Together ±2.6 %.
  const auto e = cruise_errors("preset = \"ideal\"", 1);
  CHECK(std::abs(e[0]) < 2.6);
  CHECK(std::abs(e[1]) < 2.6);
}

TEST_CASE("telematics_zscore with production sensors: the torque and speed errors, and the GNSS noise that breaks it",
          "[telematics_zscore]") {
  SECTION("production torque, speed and switches, a perfect receiver") {
    // Band from production's errors (docs/can_bus.md) on this cruise (Q ≈ 0.71, F ≈ 0.08 of T_ref):
    //   SPN 513 scale +3 % and bias +1 %, SPN 514 scale +5 % and bias +1 %: T_net +(2.1 + 1 − 0.4 − 1)/63
    //   = +2.7 %; the wheel speed's +1 % scale makes R = E/W 1 % low: −1 %;
    //   SPN 513's drift 0.05 %/√s over the ~120 s the 50 samples take: ±3σ = ±0.016/0.63 = ±2.6 %;
    //   the wheel speed's 0.02 m/s noise: σ_a = 0.028 m/s² over 1 s, 20 % of g·(C_r + α) per sample;
    //   1/(1 + x) biases the mass by +σ² = +4 %, and the trip's 50 samples leave ±3·20/√50 = ±8.5 %;
    //   the ideal run's ±2.6 %.
    // Expected +5.7 %, band [−8, +19.5] %.
    const std::string sensors =
        "preset = \"production\"\ngnss_altitude_sigma_m = 0\ngnss_altitude_drift_m_per_sqrt_s = 0\n"
        "gnss_latitude_sigma_m = 0\ngnss_latitude_drift_m_per_sqrt_s = 0\ngnss_longitude_sigma_m = 0\n"
        "gnss_longitude_drift_m_per_sqrt_s = 0\ngnss_altitude_outage_rate_per_h = 0";
    for (const int seed : {1, 2, 3}) {
      INFO("seed " << seed);
      const auto e = cruise_errors(sensors, seed);
      CHECK(e[0] > -8.0);
      CHECK(e[0] < 19.5);
      CHECK(e[1] > -8.0);
      CHECK(e[1] < 19.5);
    }
  }
  SECTION("production GNSS: the grade gate, not the road, sets the grade the estimator uses") {
    // σ 3 m on the altitude gives ΔA of σ 4.2 m per row, 0.25 of grade over 16.7 m: the gate
    // [0, 0.015] passes α by the noise, about uniformly over the gate and blind to the true 0.0075.
    // The mean sample is then m·(C_r + α)·E[1/(C_r + U)], U uniform on [0, 0.015]:
    // 0.014·ln(0.0215/0.0065)/0.015 = 1.12, times the +5.7 % above: +18 % expected, the low-biased
    // road grade of the paper's §6.2 turned into an over-estimate. Every sample has
    // C_r + α ≤ 0.0215 + 3σ_a/g (0.0086), so no estimate is below 0.014/0.030·(1 − 0.08) = 0.43·m.
    double sum = 0.0;
    for (const int seed : {1, 2, 3}) {
      INFO("seed " << seed);
      const auto e = cruise_errors("preset = \"production\"", seed);
      CHECK(e[0] > -57.0);
      CHECK(e[1] > -57.0);
      sum += e[0];
    }
    CHECK(sum / 3.0 > 5.0);  // the three-run mean is above a third of the expected bias
  }
}

}  // namespace
}  // namespace wb
