#include "estimators/longitudinal_regression.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"
#include "tests/estimators/truck_signal_simulator.hpp"

using wb::LongitudinalRegression;
using wb::SignalSnapshot;
using wb::test::TruckSignalSimulator;

namespace {

LongitudinalRegression::Options defaults() { return LongitudinalRegression::Options{}; }

}  // namespace

TEST_CASE("LongitudinalRegression: construction and invalid options", "[longitudinal_regression]") {
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  LongitudinalRegression model(truck, TruckSignalSimulator::signals(), defaults());
  CHECK(model.options().filter_cutoff_hz == 1.0);
  CHECK_FALSE(model.update(0.01, TruckSignalSimulator::snapshot()));  // nothing ever received: no sample, no crash
  auto bad = defaults();
  bad.filter_cutoff_hz = 5.0;  // Nyquist of 0.1 s
  CHECK_THROWS_AS(LongitudinalRegression(truck, TruckSignalSimulator::signals(), bad), wb::InputError);
  bad = defaults();
  bad.min_speed_mps = -1.0;
  CHECK_THROWS_AS(LongitudinalRegression(truck, TruckSignalSimulator::signals(), bad), wb::InputError);
  bad = defaults();
  bad.settle_s = -1.0;
  CHECK_THROWS_AS(LongitudinalRegression(truck, TruckSignalSimulator::signals(), bad), wb::InputError);
}

TEST_CASE("LongitudinalRegression: steady climb matches the hand calculation", "[longitudinal_regression]") {
  // Constant torque at the equilibrium speed on a 2 % grade: a = 0 and the filtered force must be
  // F = m·g·(C_r·cos θ + sin θ) = 19000·9.80665·(0.0065·cos θ + sin θ) = 4937.7 N.
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  wb::test::TruckScript script;
  script.grade_rad = std::atan(0.02);
  script.initial_speed_mps = 15.0;
  const double resist = script.mass_kg * wb::kGravity * (0.0065 * std::cos(script.grade_rad) + std::sin(script.grade_rad));
  const double aero = 0.5 * 1.2 * 5.25 * 15.0 * 15.0;
  const double force_per_nm = truck.overall_ratio(4) * truck.driveline_efficiency(4) / truck.wheel_radius_m;
  // the torque the bus can carry exactly (1 % steps of 700 N·m); the speed settles where it balances
  const double torque = std::round((resist + aero) / force_per_nm / 7.0) * 7.0;
  script.net_torque_nm = [torque](double) { return torque; };
  const double v_eq = std::sqrt((torque * force_per_nm - resist) / (0.5 * 1.2 * 5.25));
  script.initial_speed_mps = v_eq;
  wb::test::TruckSignalSimulator sim(truck, script, wb::test::BusNoise{});
  LongitudinalRegression model(truck, TruckSignalSimulator::signals(), defaults());
  SignalSnapshot bus = TruckSignalSimulator::snapshot();
  int accepted = 0;
  for (std::int64_t k = 10; k <= 20000; k += 10) {
    sim.advance_to(k, bus);
    if (model.update(static_cast<double>(k) * 1e-3, bus) && model.sample().accept) {
      ++accepted;
      const wb::RegressionSample& s = model.sample();
      CHECK(s.gear == 4);
      CHECK(s.reflected_mass_kg == Approx(truck.reflected_mass_kg(4)));
      CHECK(std::abs(s.accel_mps2) < 2e-3);  // speed quantisation 1/256 km/h over 0.1 s, filtered
      CHECK(s.force_n == Approx(resist).margin(0.5));  // aero at v_eq from the quantised speed
    }
  }
  // 20 s of 10 Hz samples minus the initial hold (1 s after the first gear frame) and settle (2 s)
  CHECK(accepted > 160);
}

TEST_CASE("LongitudinalRegression: filtered samples obey the plant equation", "[longitudinal_regression]") {
  // Sinusoidal torque, 1 % grade, no noise: residual (m + m_rot)·a − (F − m·g·θ2) only from the bus
  // quantisation (speed 1/256 km/h, torque 1 % of 700 N·m) and the 20 ms torque sampling.
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  wb::test::TruckScript script;
  script.grade_rad = std::atan(0.01);
  const double force_per_nm = truck.overall_ratio(4) * truck.driveline_efficiency(4) / truck.wheel_radius_m;
  script.net_torque_nm = [=](double t) { return 275.0 + 300.0 * std::sin(2.0 * wb::kPi * 0.25 * t); };
  wb::test::TruckSignalSimulator sim(truck, script, wb::test::BusNoise{});
  LongitudinalRegression model(truck, TruckSignalSimulator::signals(), defaults());
  SignalSnapshot bus = TruckSignalSimulator::snapshot();
  const double theta2 = 0.0065 * std::cos(script.grade_rad) + std::sin(script.grade_rad);
  double sum_r2 = 0.0, sum_f2 = 0.0;
  int n = 0;
  for (std::int64_t k = 10; k <= 60000; k += 10) {
    sim.advance_to(k, bus);
    if (model.update(static_cast<double>(k) * 1e-3, bus) && model.sample().accept) {
      const wb::RegressionSample& s = model.sample();
      const double rhs = s.force_n - script.mass_kg * wb::kGravity * theta2;
      const double r = (script.mass_kg + s.reflected_mass_kg) * s.accel_mps2 - rhs;
      sum_r2 += r * r;
      sum_f2 += rhs * rhs;
      ++n;
    }
  }
  REQUIRE(n > 500);
  const double rms_r = std::sqrt(sum_r2 / n), rms_f = std::sqrt(sum_f2 / n);
  INFO("rms residual " << rms_r << " N, rms force " << rms_f << " N, force per N·m " << force_per_nm);
  CHECK(rms_r < 0.01 * rms_f);
}

TEST_CASE("LongitudinalRegression: braking, NaN and missing signals", "[longitudinal_regression]") {
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  wb::test::TruckScript script;
  script.net_torque_nm = [](double) { return 250.0; };
  script.brake_force_n = [](double t) { return t > 10.0 && t < 12.0 ? 10000.0 : 0.0; };
  script.nan_frame = [](std::string_view name, double t) {
    return (name == wb::bus_signal::kWheelSpeed.name && t > 20.0 && t < 20.5) ||
           (name == wb::bus_signal::kActualEngineTorque.name && t > 30.0 && t < 30.2);
  };
  wb::test::TruckSignalSimulator sim(truck, script, wb::test::BusNoise{});
  LongitudinalRegression model(truck, TruckSignalSimulator::signals(), defaults());
  SignalSnapshot bus = TruckSignalSimulator::snapshot();
  for (std::int64_t k = 10; k <= 40000; k += 10) {
    sim.advance_to(k, bus);
    const double t = static_cast<double>(k) * 1e-3;
    if (model.update(t, bus)) {
      const wb::RegressionSample& s = model.sample();
      CHECK(std::isfinite(s.accel_mps2));
      CHECK(std::isfinite(s.force_n));
      if (s.accept) {
        // s.t_s closes the interval (s.t_s − 0.1, s.t_s]; frames: speed at .x03, torque at .xx7,
        // brake at .x05. Brake frames read 1 from 10.005 to 11.905; NaN speed frames 20.003–20.403;
        // NaN torque frames 30.007–30.187. Nothing may be accepted from the first bad frame until
        // the first clean interval after the last one plus settle_s = 2 s.
        INFO("sample at " << s.t_s);
        CHECK_FALSE((s.t_s > 10.0 && s.t_s < 12.003 + 0.1 + 2.0));
        CHECK_FALSE((s.t_s > 20.0 && s.t_s < 20.503 + 0.1 + 2.0));
        CHECK_FALSE((s.t_s > 30.007 && s.t_s < 30.203 + 0.1 + 2.0));
      }
    }
  }
  CHECK(model.invalid_interval_count() > 0);
}

TEST_CASE("LongitudinalRegression: it reads what the bus carries, and says what it cannot do without",
          "[longitudinal_regression]") {
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  const auto bus = [](std::initializer_list<wb::SignalName> names) {
    wb::SignalSet set;
    for (const wb::SignalName n : names) set.add(n);
    return set;
  };
  using namespace wb::bus_signal;
  CHECK_THROWS_WITH(LongitudinalRegression(truck, bus({kActualEngineTorque, kCurrentGear}), defaults()),
                    "the estimator needs the signal wheel_speed [m/s], which the bus does not carry");
  CHECK_THROWS_WITH(LongitudinalRegression(truck, bus({kWheelSpeed, kCurrentGear}), defaults()),
                    "the estimator needs the signal actual_engine_torque [1], which the bus does not carry");
  CHECK_THROWS_WITH(LongitudinalRegression(truck, bus({kWheelSpeed, kActualEngineTorque}), defaults()),
                    "the bus carries no current_gear and the vehicle has 6 gears");
  wb::NominalVehicle electric = truck;
  electric.reference_torque_nm = 0.0;
  CHECK_THROWS_WITH(LongitudinalRegression(electric, bus({kWheelSpeed, kActualEngineTorque, kCurrentGear}), defaults()),
                    Catch::Contains("neither the bus (engine_reference_torque) nor the vehicle (reference_torque_nm) has one"));
  // a motor's torque in N·m needs no reference torque; a single reduction needs no gear signal
  electric.gear_ratios = {8.0};
  electric.gear_efficiencies = {0.97};
  CHECK_NOTHROW(LongitudinalRegression(electric, bus({kWheelSpeed, kMotorTorque}), defaults()));
  // a signal in another unit than the one asked for is refused, not converted
  wb::SignalSet kmh;
  kmh.add({"wheel_speed", "km/h"});
  CHECK_THROWS_WITH(LongitudinalRegression(truck, kmh, defaults()), "signal 'wheel_speed' is carried in km/h, not in m/s");
}

TEST_CASE("LongitudinalRegression: the decoded reference torque (SPN 544) replaces the nominal once it arrives",
          "[longitudinal_regression]") {
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  wb::test::TruckScript script;
  script.initial_speed_mps = 15.0;
  script.net_torque_nm = [](double t) { return 700.0 + 200.0 * std::sin(0.5 * t); };
  // The simulator's signals plus the reference torque, fed by hand at `arrive_s` with `value`.
  wb::SignalSet with_reference = TruckSignalSimulator::signals();
  const std::size_t ref = with_reference.add(wb::bus_signal::kEngineReferenceTorque);
  struct Run {
    std::vector<wb::RegressionSample> samples;  // produced samples
    double first_t_s = -1.0;                    // time of the first produced sample
    double reference_nm = 0.0;                  // reference torque in use at the end
  };
  const auto run = [&](const wb::NominalVehicle& vehicle, bool carried, double arrive_s, double value) {
    wb::test::TruckSignalSimulator sim(truck, script, wb::test::BusNoise{});
    LongitudinalRegression model(vehicle, carried ? with_reference : TruckSignalSimulator::signals(), defaults());
    SignalSnapshot small = TruckSignalSimulator::snapshot();
    SignalSnapshot big(with_reference.size());
    Run r;
    for (std::int64_t k = 10; k <= 30000; k += 10) {
      const double t = static_cast<double>(k) * 1e-3;
      sim.advance_to(k, small);
      for (std::size_t i = 0; i < small.size(); ++i) {
        if (small.get(i).count != big.get(i).count) big.set(i, small.value(i), small.get(i).t_s);
      }
      if (carried && std::abs(t - arrive_s) < 1e-9) big.set(ref, value, t);
      if (carried && std::abs(t - (arrive_s + 5.0)) < 1e-9) big.set(ref, std::nan(""), t);  // not available: kept
      if (model.update(t, carried ? big : small)) {
        r.samples.push_back(model.sample());
        if (r.first_t_s < 0.0) r.first_t_s = t;
      }
    }
    r.reference_nm = model.reference_torque_nm();
    return r;
  };
  const Run nominal = run(truck, false, 0.0, 0.0);
  REQUIRE(nominal.samples.size() > 200);
  // The bus's value equal to the nominal: every sample identical (the closed loop's case).
  const Run same = run(truck, true, 5.0, truck.reference_torque_nm);
  REQUIRE(same.samples.size() == nominal.samples.size());
  bool identical = true;
  for (std::size_t i = 0; i < same.samples.size(); ++i) {
    identical = identical && same.samples[i].force_n == nominal.samples[i].force_n && same.samples[i].accept == nominal.samples[i].accept;
  }
  CHECK(identical);
  CHECK(same.reference_nm == truck.reference_torque_nm);
  // Twice the nominal from 5 s: the nominal before, the bus's after (a NaN at 10 s keeps it).
  const Run doubled = run(truck, true, 5.0, 2.0 * truck.reference_torque_nm);
  CHECK(doubled.reference_nm == 2.0 * truck.reference_torque_nm);
  REQUIRE(doubled.samples.size() == nominal.samples.size());
  for (std::size_t i = 0; i < doubled.samples.size(); ++i) {
    const double t = doubled.samples[i].t_s;
    if (t < 5.0) CHECK(doubled.samples[i].force_n == nominal.samples[i].force_n);
    // long after the switch (filters settled) the drive force is twice as large: F_d(2T) − aero
    if (t > 20.0) {
      const double aero = 0.5 * truck.air_density_kgpm3 * truck.drag_area_m2 * doubled.samples[i].speed_mps * doubled.samples[i].speed_mps;
      CHECK(doubled.samples[i].force_n + aero == Approx(2.0 * (nominal.samples[i].force_n + aero)).epsilon(0.02));
    }
  }
  // No nominal reference torque: the percent torque waits for the bus's; nothing is produced before.
  wb::NominalVehicle unknown = truck;
  unknown.reference_torque_nm = 0.0;
  CHECK_THROWS_AS(LongitudinalRegression(unknown, TruckSignalSimulator::signals(), defaults()), wb::InputError);
  const Run waited = run(unknown, true, 5.0, truck.reference_torque_nm);
  CHECK(waited.first_t_s > 5.0);
  CHECK(waited.samples.size() > 200);
}
