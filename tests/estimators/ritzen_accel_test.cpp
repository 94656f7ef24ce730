#include "estimators/ritzen_accel.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"
#include "estimators/low_pass_filter.hpp"
#include "estimators/resampler.hpp"
#include "estimators/estimator_registry.hpp"
#include "tests/estimators/ritzen_scenarios.hpp"
#include "tests/estimators/truck_signal_simulator.hpp"

using wb::RitzenAccel;
using wb::RitzenAccelOptions;
using wb::SignalSnapshot;
using wb::test::check_sane;
using wb::test::kLadderS;
using wb::test::kMass;
using wb::test::ladder_script;
using wb::test::run;
using wb::test::stddev;
using wb::test::TruckScript;
using wb::test::TruckSignalSimulator;

namespace {

/// ritzen_accel on the synthetic bus, which carries the wheel-based speed only.
RitzenAccelOptions synthetic_options() {
  RitzenAccelOptions o;
  o.line.speed_source = wb::WheelTorqueLine::SpeedSource::kWheelBased;
  return o;
}

/// What one closed-loop run of ritzen_accel ended with.
struct AccelRun {
  double true_mass_kg = 0.0;
  wb::Estimate estimate;
  wb::RitzenAccelDiagnostics diagnostics;
  std::vector<wb::AccelFit> fits;
  double final_error() const { return estimate.mass_kg.value / true_mass_kg - 1.0; }
  double fit_spread() const {
    std::vector<double> m;
    for (const wb::AccelFit& f : fits) m.push_back(f.mass_kg);
    return stddev(m, true_mass_kg) / true_mass_kg;
  }
};

AccelRun run_accel(wb::test::RitzenScenario s, const std::string& options = "") {
  s.estimator = "type = \"ritzen_accel\"\n" + options;
  AccelRun run;
  std::uint64_t seen = 0;
  const wb::RunResult result = wb::test::run_ritzen<RitzenAccel>(s, [&](const RitzenAccel& e) {
    run.estimate = e.estimate();
    check_sane(run.estimate);
    if (e.diagnostics().fits == seen) return;
    seen = e.diagnostics().fits;
    run.diagnostics = e.diagnostics();
    run.fits = e.fits();
  });
  run.true_mass_kg = result.true_mass_kg;
  const wb::RitzenAccelDiagnostics& d = run.diagnostics;
  INFO("fits " << d.fits << " of " << d.segments << " segments (short " << d.short_segments << ", flat "
               << d.flat_segments << ", implausible " << d.implausible << "); final " << 100.0 * run.final_error()
               << " %, fit spread " << 100.0 * run.fit_spread() << " %");
  CHECK(d.fits >= 15);
  return run;
}

}  // namespace

TEST_CASE("ritzen_accel: registration, defaults and invalid options", "[ritzen_accel]") {
  const wb::EstimatorInfo* info = wb::find_estimator("ritzen_accel");
  REQUIRE(info != nullptr);
  const auto params = wb::EstimatorParameters::defaults(info->parameters);
  CHECK(params.integer("window_events") == 15);
  CHECK(params.number("sample_period_s") == 0.01);
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  const wb::SignalSet& bus = TruckSignalSimulator::signals();
  CHECK_THROWS_WITH(RitzenAccel("a", truck, bus, RitzenAccelOptions{}), Catch::Contains("front_axle_speed"));
  RitzenAccelOptions o = synthetic_options();
  o.min_points_s = 30.0;  // longer than window_s
  CHECK_THROWS_AS(RitzenAccel("a", truck, bus, o), wb::InputError);
  o = synthetic_options();
  o.window_events = 2;
  CHECK_THROWS_AS(RitzenAccel("a", truck, bus, o), wb::InputError);
  const RitzenAccel fresh("a", truck, bus, synthetic_options());
  CHECK_FALSE(fresh.estimate().mass_kg.valid);
  CHECK(std::isnan(fresh.estimate().mass_kg.value));
}

TEST_CASE("ritzen_accel: the exact model's bus gives the mass back", "[ritzen_accel]") {
  // One segment per ladder cycle: gears 2–5 at 602 N·m (shifts bridged, their points left out),
  // closed by the 6 s of braking; its four clusters of acceleration (≈ 0.94, 0.49, 0.27,
  // 0.15 m/s²) are the thesis's Fig. 6.3 in miniature. The model is the simulator's, torque
  // exact; the speed's 1/256 km/h (σ_q = 0.3 mm/s) on a spread of 0.3 m/s² over ~1400 points moves
  // the slope by far less than 0.1 %: the tolerance 0.5 % is that with room for the Butterworth's
  // start within each gear (the line holds through it).
  TruckSignalSimulator sim(wb::test::truck_4x2_19t(), ladder_script(), wb::test::BusNoise{});
  SignalSnapshot bus = TruckSignalSimulator::snapshot();
  RitzenAccel est("a", wb::test::truck_4x2_19t(), TruckSignalSimulator::signals(), synthetic_options());
  run(est, sim, bus, 16.0 * kLadderS, check_sane);
  const wb::RitzenAccelDiagnostics& d = est.diagnostics();
  INFO("fits " << d.fits << " of " << d.segments << ", short " << d.short_segments << ", flat " << d.flat_segments);
  CHECK(d.fits >= 15);
  REQUIRE(est.estimate().mass_kg.valid);
  CHECK(est.estimate().mass_kg.value == Approx(kMass).epsilon(0.005));
  for (const wb::AccelFit& f : est.fits()) CHECK(f.mass_kg == Approx(kMass).epsilon(0.01));
  CHECK(est.estimate().grade_rad.value == Approx(std::atan(0.01)).margin(0.002));
}

TEST_CASE("ritzen_accel: robust to standstill, constant driving, zero torque and NaN", "[ritzen_accel]") {
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  SECTION("standstill") {
    TruckScript s = ladder_script(0.0);
    s.initial_speed_mps = 0.0;
    s.hold_at_standstill = true;
    TruckSignalSimulator sim(truck, s, wb::test::BusNoise{});
    SignalSnapshot bus = TruckSignalSimulator::snapshot();
    RitzenAccel est("a", truck, TruckSignalSimulator::signals(), synthetic_options());
    run(est, sim, bus, 60.0, check_sane);
    CHECK(est.diagnostics().fits == 0);
    CHECK_FALSE(est.estimate().mass_kg.valid);
  }
  SECTION("constant cruise: no spread of acceleration, no fit (the gate)") {
    TruckScript s = ladder_script();
    s.initial_speed_mps = 15.0;
    s.gear = [](double) { return 4; };
    s.brake_force_n = [](double) { return 0.0; };
    const double resist = kMass * wb::kGravity * (truck.rolling_resistance_coeff + 0.01) +
                          0.5 * truck.air_density_kgpm3 * truck.drag_area_m2 * 225.0;
    const double torque = resist * truck.wheel_radius_m / (truck.overall_ratio(4) * truck.driveline_efficiency(4));
    s.net_torque_nm = [torque](double) { return torque; };
    TruckSignalSimulator sim(truck, s, wb::test::BusNoise{});
    SignalSnapshot bus = TruckSignalSimulator::snapshot();
    RitzenAccel est("a", truck, TruckSignalSimulator::signals(), synthetic_options());
    run(est, sim, bus, 100.0, check_sane);
    CHECK(est.diagnostics().segments >= 4);
    CHECK(est.diagnostics().flat_segments == est.diagnostics().segments);
    CHECK_FALSE(est.estimate().mass_kg.valid);
  }
  SECTION("NaN frames") {
    TruckScript s = ladder_script();
    s.nan_frame = [](std::string_view name, double t) {
      return (name == "wheel_speed" && std::fmod(t, 11.0) > 3.0 && std::fmod(t, 11.0) < 3.15) ||
             (name == "actual_engine_torque" && std::fmod(t, 13.0) > 1.0 && std::fmod(t, 13.0) < 1.05);
    };
    TruckSignalSimulator sim(truck, s, wb::test::BusNoise{});
    SignalSnapshot bus = TruckSignalSimulator::snapshot();
    RitzenAccel est("a", truck, TruckSignalSimulator::signals(), synthetic_options());
    run(est, sim, bus, 18.0 * kLadderS, check_sane);
    REQUIRE(est.estimate().mass_kg.valid);
    CHECK(est.estimate().mass_kg.value == Approx(kMass).epsilon(0.01));
  }
}

TEST_CASE("ritzen_accel: noise-free on the truck's full driveline recovers the mass", "[ritzen_accel]") {
  // As ritzen_shift's test (the rated truck, 1 % grade, ideal sensors, no accessories) on the
  // heavy-duty UDDS: the CBD cycle's 14 launches give one fit each, one short of the window.
  // Quantisation moves a fit over hundreds of points by far less than ritzen_shift's two windows
  // (≤ 0.1 %); what is left is the rigid line model against the compliant driveline and the
  // torque lag seen through the 1 Hz filter (not derived; −1.0 % on the CBD and the UDDS
  // cycles, docs). Tolerance 2 %, as ritzen_shift's.
  wb::test::RitzenScenario s;
  s.cycle = "cycles/udds_hdv_heavy_duty.csv";
  s.truth = "accessory_scale = 0";
  const AccelRun r = run_accel(s);
  REQUIRE(r.estimate.mass_kg.valid);
  CHECK(std::abs(r.final_error()) < 0.02);
  double grade = 0.0;
  for (const wb::AccelFit& f : r.fits) grade += f.grade_rad / static_cast<double>(r.fits.size());
  CHECK(grade == Approx(std::atan(0.01)).margin(0.003));
}

TEST_CASE("ritzen_accel: production sensors, error within the band of their noise", "[ritzen_accel]") {
  // The truck as above (UDDS) with the `production` preset, six seeds. Expected error of each fit:
  //  - the scale errors, as for ritzen_shift: +3 % torque, −1 % from the speed's +1 %: +1.7 %;
  //    the torque's bias and drift are constant within a segment and go to the intercept l;
  //  - errors in variables: the speed noise (σ_v = 0.02 m/s per 10 Hz frame) reaches x through the
  //    estimator's own chain (linear resampling, eq. 5.2, 1 Hz Butterworth) as white-ish noise n_x
  //    of variance σ_n², computed below by running that chain on noise alone; least squares shrinks
  //    the slope by σ_n²/σ_x,i², σ_x,i the fit's own spread of accelerations (noise included).
  // Band: each seed's final error within 1.7 % − mean(σ_n²/σ_x,i²) ± 3·σ̂, σ̂ the trimmed mean's
  // own standard error (Estimate::mass_kg.variance, from the fits' scatter).
  double sigma_n2 = 0.0;
  {
    wb::Resampler v(0.25);
    wb::LowPassFilter lp(1.0, 0.01);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal(0.0, 0.02);
    int pushed = 0;
    const auto speed = [&](int k) {  // the 100 Hz speed at k, frames pushed as they would arrive
      while (0.1 * pushed <= 0.01 * k + 0.1) v.push(0.1 * pushed++, normal(rng));
      return v.interpolate(0.01 * k);
    };
    double vm2 = speed(0), vm1 = speed(1), sum2 = 0.0;
    int n = 0;
    for (int k = 2; k < 200000; ++k) {  // 2000 s
      const double v0 = speed(k);
      const double a = lp.step((v0 - vm2) / 0.02);  // eq. 5.2, then the Butterworth
      vm2 = vm1;
      vm1 = v0;
      if (k > 1000) {
        sum2 += a * a;
        ++n;
      }
    }
    sigma_n2 = sum2 / n;
  }
  INFO("sigma_n = " << std::sqrt(sigma_n2) << " m/s^2");
  const double bias = 1.03 * (1.0 - 0.003) / 1.01 - 1.0;
  for (int seed = 1; seed <= 6; ++seed) {
    wb::test::RitzenScenario s;
    s.cycle = "cycles/udds_hdv_heavy_duty.csv";
    s.truth = "accessory_scale = 0";
    s.sensors = "preset = \"production\"";
    s.seed = seed;
    const AccelRun r = run_accel(s);
    REQUIRE(r.estimate.mass_kg.valid);
    double shrink = 0.0;
    const std::size_t from = r.fits.size() - 15;
    for (std::size_t i = from; i < r.fits.size(); ++i) shrink += sigma_n2 / std::pow(r.fits[i].accel_std_mps2, 2) / 15.0;
    const double expected = bias - shrink;
    const double sigma = std::sqrt(r.estimate.mass_kg.variance) / r.true_mass_kg;
    INFO("seed " << seed << ": error " << 100.0 * r.final_error() << " %, expected " << 100.0 * expected << " ± "
                 << 100.0 * sigma << " %");
    CHECK(std::abs(r.final_error() - expected) < 3.0 * sigma + 0.005);
  }
}

TEST_CASE("ritzen_accel: measure (prints the figures of the docs)", "[.measure]") {
  for (const char* sensors : {"preset = \"ideal\"", "preset = \"production\""}) {
    for (const char* cutoff : {"filter_cutoff_hz = 3", "filter_cutoff_hz = 1", "filter_cutoff_hz = 0.5", "filter_cutoff_hz = 0.3",
                               "filter_cutoff_hz = 1\n# accessories on"}) {
      for (const char* cycle : {"cycles/cbd_bus.csv", "cycles/udds_hdv_heavy_duty.csv"}) {
        wb::test::RitzenScenario s;
        s.sensors = sensors;
        s.truth = std::string(cutoff).find("accessories on") != std::string::npos ? "" : "accessory_scale = 0";
        s.cycle = cycle;
        const AccelRun r = run_accel(s, cutoff);
        WARN(cycle << " " << sensors << " " << cutoff << ": fits " << r.diagnostics.fits << "/" << r.diagnostics.segments
                   << " (short " << r.diagnostics.short_segments << ", flat " << r.diagnostics.flat_segments
                   << ", implausible " << r.diagnostics.implausible << ") final " << 100.0 * r.final_error()
                   << " % spread " << 100.0 * r.fit_spread() << " %");
      }
    }
  }
}

TEST_CASE("ritzen_accel: a grade that changes within a segment biases it; the shift method is not hurt",
          "[ritzen_accel]") {
  // The thesis's C4-6 ("this does not work in a real situation when the slope and headwind changes
  // during the collection of data", §4.1), which is why it estimates at gear shifts: the truck on
  // the heavy-duty UDDS, ideal sensors, no accessories, on a road whose grade is 1 % ± 2 % with a
  // wavelength of 300 m (an acceleration through the gears covers 100–300 m), against the same at
  // a constant 1 %. Within a segment the intercept l moves with the grade, and the grade moves with
  // the acceleration (uphill slows the truck), so least squares puts part of it into the slope.
  // ritzen_shift's two points are 0.3–1 s apart: the grade hardly changes between them.
  const auto final_error = [](const char* type, const char* road) {
    wb::test::RitzenScenario s;
    s.cycle = "cycles/udds_hdv_heavy_duty.csv";
    s.truth = "accessory_scale = 0";
    s.road = road;
    s.estimator = std::string("type = \"") + type + "\"";
    wb::Estimate last;
    const wb::RunResult r = wb::test::run_ritzen<wb::Estimator>(s, [&](const wb::Estimator& e) {
      last = e.estimate();
      check_sane(last);
    });
    REQUIRE(last.mass_kg.valid);
    return last.mass_kg.value / r.true_mass_kg - 1.0;
  };
  const char* flat = "grade_pct = 1";
  const char* rolling = "profile = \"sinusoid\"\nmean_grade_pct = 1\namplitude_pct = 2\nwavelength_m = 300\nlength_m = 20000";
  const double accel_flat = final_error("ritzen_accel", flat);
  const double accel_rolling = final_error("ritzen_accel", rolling);
  const double shift_rolling = final_error("ritzen_shift", rolling);
  INFO("ritzen_accel: constant grade " << 100.0 * accel_flat << " %, rolling " << 100.0 * accel_rolling
                                      << " %; ritzen_shift rolling " << 100.0 * shift_rolling << " %");
  CHECK(std::abs(accel_flat) < 0.02);
  CHECK(std::abs(accel_rolling) > 0.08);
  CHECK(std::abs(shift_rolling) < 0.02);
}
