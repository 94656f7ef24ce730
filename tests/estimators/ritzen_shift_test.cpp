#include "estimators/ritzen_shift.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"
#include "estimators/estimator_registry.hpp"
#include "tests/estimators/ritzen_scenarios.hpp"
#include "tests/estimators/truck_signal_simulator.hpp"

using wb::RitzenShift;
using wb::RitzenShiftOptions;
using wb::SignalSnapshot;
using wb::test::TruckScript;
using wb::test::TruckSignalSimulator;
using wb::test::kLadderS;
using wb::test::kMass;
using wb::test::check_sane;
using wb::test::ladder_braking;
using wb::test::ladder_gear;
using wb::test::ladder_script;
using wb::test::run;
using wb::test::stddev;

namespace {

/// ritzen_shift on the synthetic bus, which carries the wheel-based speed only (no EBC2, no ETC1).
RitzenShiftOptions synthetic_options() {
  RitzenShiftOptions o;
  o.line.speed_source = wb::WheelTorqueLine::SpeedSource::kWheelBased;
  return o;
}

}  // namespace

TEST_CASE("ritzen_shift: registration, defaults and invalid options", "[ritzen_shift]") {
  const wb::EstimatorInfo* info = wb::find_estimator("ritzen_shift");
  REQUIRE(info != nullptr);
  const auto params = wb::EstimatorParameters::defaults(info->parameters);
  CHECK(params.integer("window_events") == 15);  // [Ritzén 1998] ch. 6
  CHECK(params.number("sample_period_s") == 0.01);  // §5.1: 100 Hz
  CHECK(params.integer("speed_source") == 0);   // the ABS front wheels
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  const wb::SignalSet& bus = TruckSignalSimulator::signals();
  // the simulator's bus has no front axle speed: the default speed source is refused, by name
  CHECK_THROWS_WITH(RitzenShift("s", truck, bus, RitzenShiftOptions{}), Catch::Contains("front_axle_speed"));
  RitzenShiftOptions o = synthetic_options();
  o.min_events = 16;  // more than the window
  CHECK_THROWS_AS(RitzenShift("s", truck, bus, o), wb::InputError);
  o = synthetic_options();
  o.line.filter_cutoff_hz = 50.0;  // Nyquist of 100 Hz
  CHECK_THROWS_AS(RitzenShift("s", truck, bus, o), wb::InputError);
  o = synthetic_options();
  o.max_window_b_s = 0.1;  // below min_window_b_s
  CHECK_THROWS_AS(RitzenShift("s", truck, bus, o), wb::InputError);
  // a bus without the gear: refused by the registry, naming it
  wb::SignalSet no_gear;
  no_gear.add(wb::bus_signal::kFrontAxleSpeed);
  no_gear.add(wb::bus_signal::kActualEngineTorque);
  CHECK_THROWS_WITH(wb::make_estimator("ritzen_shift", "s", wb::EstimatorParameters{}, truck, no_gear),
                    Catch::Contains("current_gear"));
  const RitzenShift fresh("s", truck, bus, synthetic_options());
  CHECK_FALSE(fresh.estimate().mass_kg.valid);
  CHECK(std::isnan(fresh.estimate().mass_kg.value));
  CHECK(std::isnan(fresh.estimate().rolling_resistance_coeff.value));
}

TEST_CASE("ritzen_shift: the exact model's bus gives the mass back", "[ritzen_shift]") {
  // The simulator integrates the estimator's own model (rigid, the nominal parameters), so the line
  // through A and B has the true slope; what is left is the wheel-speed quantisation of 1/256 km/h
  // (σ_q = 0.3 mm/s per 10 Hz frame), which moves a window's mean acceleration by about
  // √2·σ_q/0.4 s ≈ 1 mm/s² against a contrast a_A − a_B of 0.3–1.1 m/s²: ≤ 0.4 % per event, less
  // in the trimmed mean of 13. The tolerance 0.5 % is that bound.
  TruckSignalSimulator sim(wb::test::truck_4x2_19t(), ladder_script(), wb::test::BusNoise{});
  SignalSnapshot bus = TruckSignalSimulator::snapshot();
  RitzenShift est("s", wb::test::truck_4x2_19t(), TruckSignalSimulator::signals(), synthetic_options());
  run(est, sim, bus, 6.0 * kLadderS, check_sane);
  const wb::RitzenShiftDiagnostics& d = est.diagnostics();
  INFO("events " << d.events << ", no A " << d.no_point_a << ", short B " << d.short_b << ", contrast " << d.small_contrast
                 << ", implausible " << d.implausible);
  CHECK(d.events == 18);  // three a cycle, every one
  REQUIRE(est.estimate().mass_kg.valid);
  CHECK(est.estimate().mass_kg.value == Approx(kMass).epsilon(0.005));
  for (const wb::ShiftEvent& e : est.events()) CHECK(e.mass_kg == Approx(kMass).epsilon(0.01));
  CHECK(est.estimate().mass_kg.variance >= 0.0);
  // grade: sin θ = l/(m·g·r_w) − C_r; the model's cos θ ≈ 1 costs C_r·θ²/2 (nothing here)
  CHECK(est.estimate().grade_rad.value == Approx(std::atan(0.01)).margin(0.002));
}

TEST_CASE("ritzen_shift: robust to standstill, constant driving, zero torque, NaN and missing signals",
          "[ritzen_shift]") {
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  SECTION("standstill") {
    TruckScript s = ladder_script();
    s.initial_speed_mps = 0.0;
    s.hold_at_standstill = true;
    s.net_torque_nm = [](double) { return 0.0; };
    s.gear = [](double t) { return std::fmod(t, 5.0) < 2.5 ? 1 : 0; };  // in and out of gear, standing
    s.brake_force_n = [](double) { return 5000.0; };
    TruckSignalSimulator sim(truck, s, wb::test::BusNoise{});
    SignalSnapshot bus = TruckSignalSimulator::snapshot();
    RitzenShift est("s", truck, TruckSignalSimulator::signals(), synthetic_options());
    run(est, sim, bus, 30.0, check_sane);
    CHECK(est.diagnostics().events == 0);
    CHECK_FALSE(est.estimate().mass_kg.valid);
  }
  SECTION("constant cruise in one gear: no shift, no estimate") {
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
    RitzenShift est("s", truck, TruckSignalSimulator::signals(), synthetic_options());
    run(est, sim, bus, 60.0, check_sane);
    CHECK(est.diagnostics().disengagements == 0);
    CHECK_FALSE(est.estimate().mass_kg.valid);
  }
  SECTION("zero torque: point A needs the engine driving") {
    TruckScript s = ladder_script(0.0);
    s.hold_at_standstill = true;
    TruckSignalSimulator sim(truck, s, wb::test::BusNoise{});
    SignalSnapshot bus = TruckSignalSimulator::snapshot();
    RitzenShift est("s", truck, TruckSignalSimulator::signals(), synthetic_options());
    run(est, sim, bus, 3.0 * kLadderS, check_sane);
    CHECK(est.diagnostics().disengagements > 0);
    CHECK(est.diagnostics().events == 0);
    CHECK(est.diagnostics().no_point_a == est.diagnostics().disengagements);
  }
  SECTION("NaN frames and dropped frames") {
    TruckScript s = ladder_script();
    // every 11 s a NaN wheel speed, every 13 s a NaN torque, and 30 % of gear frames lost; each
    // NaN restarts the filters (settle_s), so an event whose window it falls in is lost
    s.nan_frame = [](std::string_view name, double t) {
      const double tau = std::fmod(t, 11.0), sigma = std::fmod(t, 13.0);
      return (name == "wheel_speed" && tau > 3.0 && tau < 3.15) || (name == "actual_engine_torque" && sigma > 1.0 && sigma < 1.05);
    };
    s.drop_frame = [](std::string_view name, double t) { return name == "current_gear" && std::fmod(t * 10.0, 3.0) < 0.9; };
    TruckSignalSimulator sim(truck, s, wb::test::BusNoise{});
    SignalSnapshot bus = TruckSignalSimulator::snapshot();
    RitzenShift est("s", truck, TruckSignalSimulator::signals(), synthetic_options());
    run(est, sim, bus, 12.0 * kLadderS, check_sane);
    INFO("events " << est.diagnostics().events);
    CHECK(est.diagnostics().events >= 15);  // the holes cost some events, not the estimate
    REQUIRE(est.estimate().mass_kg.valid);
    CHECK(est.estimate().mass_kg.value == Approx(kMass).epsilon(0.01));
  }
  SECTION("a bus with the speed, torque and gear only") {
    wb::SignalSet reduced;
    const std::size_t speed = reduced.add(wb::bus_signal::kWheelSpeed);
    const std::size_t torque = reduced.add(wb::bus_signal::kActualEngineTorque);
    const std::size_t gear = reduced.add(wb::bus_signal::kCurrentGear);
    const wb::SignalSet& full = TruckSignalSimulator::signals();
    TruckSignalSimulator sim(truck, ladder_script(), wb::test::BusNoise{});
    SignalSnapshot bus = TruckSignalSimulator::snapshot();
    SignalSnapshot small(reduced.size());
    RitzenShift est("s", truck, reduced, synthetic_options());
    std::uint64_t seen[3] = {0, 0, 0};
    for (std::int64_t k = 10; k <= static_cast<std::int64_t>(6.0 * kLadderS * 1000.0); k += 10) {
      sim.advance_to(k, bus);
      const std::size_t from[3] = {full.find(wb::bus_signal::kWheelSpeed), full.find(wb::bus_signal::kActualEngineTorque),
                                   full.find(wb::bus_signal::kCurrentGear)};
      const std::size_t to[3] = {speed, torque, gear};
      for (int i = 0; i < 3; ++i) {
        const wb::SignalValue& v = bus.get(from[i]);
        if (v.count != seen[i]) small.set(to[i], v.value, v.t_s);
        seen[i] = v.count;
      }
      est.update(static_cast<double>(k) * 1e-3, small);
      check_sane(est.estimate());
    }
    // without SPN 514 the friction (10 % of T_ref) is taken as 0: M_c reads 70 N·m high on 602,
    // the slope k = Δy/Δx rises by 70·K_g·η/(m·r_w²·Δx) ≈ 11.6 %. That is what the bus allows.
    CHECK(est.diagnostics().events == 18);
    REQUIRE(est.estimate().mass_kg.valid);
    CHECK(est.estimate().mass_kg.value > kMass * 1.05);
  }
}

TEST_CASE("ritzen_shift: gates: brake, gear validity", "[ritzen_shift]") {
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  SECTION("a gear held shorter than gear_validity_s gives no point A") {
    RitzenShiftOptions o = synthetic_options();
    o.gear_validity_s = 4.5;  // longer than the ladder's 4 s in each gear
    TruckSignalSimulator sim(truck, ladder_script(), wb::test::BusNoise{});
    SignalSnapshot bus = TruckSignalSimulator::snapshot();
    RitzenShift est("s", truck, TruckSignalSimulator::signals(), o);
    run(est, sim, bus, 3.0 * kLadderS, check_sane);
    CHECK(est.diagnostics().events == 0);
    CHECK(est.diagnostics().no_point_a == est.diagnostics().disengagements);
  }
  SECTION("braking through the shift leaves no point B") {
    TruckScript s = ladder_script();
    s.brake_force_n = [](double t) { return ladder_gear(t) == 0 || ladder_braking(t) ? 1000.0 : 0.0; };
    TruckSignalSimulator sim(truck, s, wb::test::BusNoise{});
    SignalSnapshot bus = TruckSignalSimulator::snapshot();
    RitzenShift est("s", truck, TruckSignalSimulator::signals(), synthetic_options());
    run(est, sim, bus, 3.0 * kLadderS, check_sane);
    CHECK(est.diagnostics().events == 0);
    CHECK(est.diagnostics().short_b > 0);
  }
}

// ---- on the real plant (closed loop: full driveline, J1939 bus) ----

namespace {

/// What one closed-loop run of ritzen_shift ended with.
struct ShiftRun {
  double true_mass_kg = 0.0;
  wb::Estimate estimate;
  wb::RitzenShiftDiagnostics diagnostics;
  std::vector<wb::ShiftEvent> events;
  /// relative error of the trimmed mean at the end, and the spread of single events about the truth
  double final_error() const { return estimate.mass_kg.value / true_mass_kg - 1.0; }
  double event_spread() const {
    std::vector<double> m;
    for (const wb::ShiftEvent& e : events) m.push_back(e.mass_kg);
    return stddev(m, true_mass_kg) / true_mass_kg;
  }
};

ShiftRun run_shift_text(const std::string& text) {
  ShiftRun run;
  std::uint64_t seen = 0;
  const wb::RunResult result = wb::test::run_ritzen_text<RitzenShift>(text, [&](const RitzenShift& e) {
    run.estimate = e.estimate();
    check_sane(run.estimate);
    if (e.diagnostics().events == seen) return;
    seen = e.diagnostics().events;
    run.diagnostics = e.diagnostics();
    run.events = e.events();
  });
  run.true_mass_kg = result.true_mass_kg;
  INFO("events " << run.diagnostics.events << " of " << run.diagnostics.disengagements << " disengagements (no A "
                 << run.diagnostics.no_point_a << ", short B " << run.diagnostics.short_b << ", contrast "
                 << run.diagnostics.small_contrast << ", implausible " << run.diagnostics.implausible << "); final "
                 << 100.0 * run.final_error() << " %, event spread " << 100.0 * run.event_spread() << " %");
  CHECK(run.diagnostics.events >= 15);
  return run;
}

ShiftRun run_shift(const wb::test::RitzenScenario& s) { return run_shift_text(wb::test::scenario_text(s)); }

/// A shipped scenario with ritzen_shift for its estimator, the accessories off (they bias the mass
/// by T_acc/M_c, C4-9) and `truth` and `sensors` lines added.
std::string shipped_shift(const std::string& name, const std::string& truth, const std::string& sensors) {
  std::string text = wb::test::shipped_text(name);
  text = wb::test::edited(text, "type = \"rls_mff\"", "type = \"ritzen_shift\"");
  text = wb::test::edited(text, "[truth]\n", "[truth]\naccessory_scale = 0\n" + truth + "\n");
  return text + "\n[sensors]\n" + sensors + "\n";
}

}  // namespace

TEST_CASE("ritzen_shift: measure (prints the figures of the docs)", "[.measure]") {
  const wb::test::TempDir dir;
  const std::string solo = wb::test::solo_tractor(dir);
  struct Case {
    std::string vehicle;
    double payload;
    std::string truth;
  };
  for (const Case& c : {Case{"vehicles/truck_4x2_19t.toml", 11000.0, ""},
                        Case{"vehicles/truck_4x2_19t.toml", 11000.0, "accessory_scale = 0"},
                        Case{"vehicles/tractor_6x2_trailer.toml", 12000.0, "accessory_scale = 0"},
                        Case{"vehicles/tractor_6x2_trailer.toml", 12000.0, "accessory_scale = 0\ncoupling_play_mm = 0"},
                        Case{solo, 19500.0, "accessory_scale = 0"}}) {
    for (const char* sensors : {"preset = \"ideal\"", "preset = \"production\""}) {
      wb::test::RitzenScenario s;
      s.vehicle = c.vehicle;
      s.payload_kg = c.payload;
      s.sensors = sensors;
      s.truth = c.truth;
      const ShiftRun r = run_shift(s);
      const wb::RitzenShiftDiagnostics& d = r.diagnostics;
      WARN(c.vehicle << " " << sensors << " " << c.truth << ": events " << d.events << "/" << d.disengagements << " (no A "
                     << d.no_point_a << ", short B " << d.short_b << ", contrast " << d.small_contrast << ", implausible "
                     << d.implausible << ") final " << 100.0 * r.final_error() << " % spread " << 100.0 * r.event_spread()
                     << " %");
    }
  }
}

TEST_CASE("ritzen_shift: noise-free on the truck's full driveline recovers the mass", "[ritzen_shift]") {
  // truck_4x2_19t at its rated 18.5 t through the CBD cycle (14 launches, 1→4th) on a 1 % grade,
  // ideal sensors, accessories off (they are not on the bus and bias the mass by T_acc/M_c, the
  // thesis's C4-9: +9 % with the truck's own, docs/estimators/ritzen_shift.md). What is left:
  //  - quantisation: SPN 513 in 1 % steps (±3.5 N·m on M_c ≈ 300–600 N·m: ≤ 1.2 % per event,
  //    uniform, ≤ 0.35 % in the trimmed mean of 13); the speed's 1/256 km/h ≤ 0.4 % per event;
  //  - what the rigid line model leaves out: the shafts' compliance ringing into window B and the
  //    engine's torque lag; not derived here; on the solo tractor and this truck it measures
  //    −0.2 … −0.7 % (docs).
  // The tolerance 2 % is the quantisation's 0.75 % plus 1.25 % for the compliance.
  wb::test::RitzenScenario s;
  s.truth = "accessory_scale = 0";
  const ShiftRun r = run_shift(s);
  REQUIRE(r.estimate.mass_kg.valid);
  CHECK(std::abs(r.final_error()) < 0.02);
  CHECK(r.event_spread() < 0.03);  // single events, too: none of the thesis's "vary a lot" without noise
  // grade: sin θ = l/(m·g·r_w) − C_r; the mean of the events within 0.3 % grade of the true 1 %
  double grade = 0.0;
  for (const wb::ShiftEvent& e : r.events) grade += e.grade_rad / static_cast<double>(r.events.size());
  CHECK(grade == Approx(std::atan(0.01)).margin(0.003));
}

TEST_CASE("ritzen_shift: a step in mass at a stop is followed within a window of events", "[ritzen_shift]") {
  // 5.5 t unloaded at the CBD cycle's 7th stop (18.5 t → 13 t; the thesis's gravel truck, §5.5):
  // the sliding window is full of new events after 15 more, so at the end (7 launches later, about
  // 20 events) the estimate is the new mass, within the noise-free tolerance of 2 %.
  wb::test::RitzenScenario s;
  s.truth = "accessory_scale = 0";
  s.extra = "[[payload_events]]\nstop = 7\nmass_change_kg = -5500";
  wb::Estimate last;
  wb::test::run_ritzen<RitzenShift>(s, [&](const RitzenShift& e) {
    last = e.estimate();
    check_sane(last);
  });
  REQUIRE(last.mass_kg.valid);
  CHECK(last.mass_kg.value == Approx(13000.0).epsilon(0.02));
}

TEST_CASE("ritzen_shift: production sensors, error within the band of their noise", "[ritzen_shift]") {
  // The reference scenario truck_udds_hdv.toml (the rated truck, heavy-duty UDDS, 2 % grade) with
  // ritzen_shift, the `production` preset and the accessories off, six seeds.
  // What production adds (can/sensors.cpp):
  //  - bias: SPN 513 +3 % scale, SPN 514 +5 %: M_c reads 1.03·M_c − 0.02·M_f (M_f ≈ 0.08·T_ref:
  //    −0.3 %); the speed +1 % scale: Δx and so k = Δy/Δx −1 %. Net +1.7 %; the torque biases (1 %
  //    each of SPN 513 and 514) cancel in M_c.
  //  - per event, white: the speed's σ_v = 0.02 m/s per 10 Hz frame. A window's mean ω̇_w is the
  //    difference of the filtered speed at its ends over its length, so σ(a_A − a_B) ≤
  //    σ_v·√(2/T_A² + 2/T_B²) (the Butterworth only lowers σ_v: a bound); SPN 513's σ 1 % over the
  //    T_A/20 ms frames of window A: σ(M_c) = 0.01·T_ref/√(T_A/0.02 s). Relative per event:
  //    σ_i² = (σ_Δa/Δa_i)² + (σ(M_c)/M_c,i)²; the trimmed mean of the last 15: σ_m ≈ √(Σσ_i²)/13.
  //  - common to all events: SPN 513's drift, 0.05 %·T_ref/√s, σ_d = 0.0005·√t·T_ref/M̄_c at the
  //    events' mean time t.
  // Each seed's final error lies within 1.7 % ± 3·√(σ_m² + σ_d²), their mean within ±3σ/√6.
  constexpr int kSeeds = 6;
  const double t_ref = 700.0, bias = 1.03 * (1.0 - 0.003) / 1.01 - 1.0;
  double sum = 0.0, var_sum = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const std::string text = wb::test::edited(shipped_shift("truck_udds_hdv", "", "preset = \"production\""), "seed = 1",
                                              "seed = " + std::to_string(seed));
    const ShiftRun r = run_shift_text(text);
    REQUIRE(r.estimate.mass_kg.valid);
    REQUIRE(r.events.size() >= 15);
    double var_m = 0.0, t_mean = 0.0, torque_mean = 0.0;
    for (std::size_t i = r.events.size() - 15; i < r.events.size(); ++i) {
      const wb::ShiftEvent& e = r.events[i];
      const double t_a = 0.5;  // window_a_s
      const double sigma_da = 0.02 * std::sqrt(2.0 / (t_a * t_a) + 2.0 / (e.window_b_s * e.window_b_s));
      const double da = (e.x_a - e.x_b) * 0.5;  // r_w = 0.5 m
      const double sigma_torque = 0.01 * t_ref / std::sqrt(t_a / 0.02);
      var_m += std::pow(sigma_da / da, 2) + std::pow(sigma_torque / e.torque_a_nm, 2);
      t_mean += e.t_s / 15.0;
      torque_mean += e.torque_a_nm / 15.0;
    }
    var_m /= 13.0 * 13.0;
    const double var_d = std::pow(0.0005 * std::sqrt(t_mean) * t_ref / torque_mean, 2);
    const double sigma = std::sqrt(var_m + var_d);
    INFO("seed " << seed << ": error " << 100.0 * r.final_error() << " %, predicted " << 100.0 * bias << " ± "
                 << 100.0 * sigma << " % (noise " << 100.0 * std::sqrt(var_m) << ", drift " << 100.0 * std::sqrt(var_d) << ")");
    CHECK(std::abs(r.final_error() - bias) < 3.0 * sigma);
    sum += r.final_error();
    var_sum += sigma * sigma;
  }
  const double mean = sum / kSeeds, sigma_mean = std::sqrt(var_sum) / kSeeds;
  INFO("mean error " << 100.0 * mean << " %, predicted " << 100.0 * bias << " ± " << 100.0 * sigma_mean << " %");
  CHECK(std::abs(mean - bias) < 3.0 * sigma_mean);
}

TEST_CASE("ritzen_shift: worse with a trailer than without (the thesis's ±20 % against ±10 %)", "[ritzen_shift]") {
  // The fair comparison: the shipped tractor_udds_hdv.toml (the tractor-trailer at 40 t through the
  // heavy-duty UDDS on 1 %) against the same tractor without its semi-trailer (test::solo_tractor:
  // the trailer's tables cut out, its brakes added to the tractor's) at the same 40 t (payload
  // 31.5 t on the tractor instead of 24 t on the trailer): the same driveline and shift schedule,
  // cycle, grade, estimator options; ideal sensors and no accessories, so that what differs is the
  // fifth-wheel coupling (4 mm of play, 10 MN/m) and the trailer's wheels. As a control the
  // combination runs once more with the play taken out. [Ritzén 1998] puts the trailer's loss on
  // "the vehicle shuffle caused by the play between the truck and the trailer", and its single
  // estimates' σ rose 3.5× (Figs. 6.4/6.5, C4-3).
  const wb::test::TempDir dir;
  const std::string ideal = "preset = \"ideal\"";
  const ShiftRun trailer = run_shift_text(shipped_shift("tractor_udds_hdv", "", ideal));
  const ShiftRun no_play = run_shift_text(shipped_shift("tractor_udds_hdv", "coupling_play_mm = 0", ideal));
  std::string solo_text = shipped_shift("tractor_udds_hdv", "", ideal);
  solo_text = wb::test::edited(solo_text, wb::test::library_dir() + "/vehicles/tractor_6x2_trailer.toml", wb::test::solo_tractor(dir));
  solo_text = wb::test::edited(solo_text, "payload_kg = 24000", "payload_kg = 31500");
  const ShiftRun solo = run_shift_text(solo_text);
  REQUIRE(trailer.true_mass_kg == Approx(solo.true_mass_kg));
  INFO("final: trailer " << 100.0 * trailer.final_error() << " %, without play " << 100.0 * no_play.final_error()
                         << " %, solo " << 100.0 * solo.final_error() << " %; single events' spread: trailer "
                         << 100.0 * trailer.event_spread() << " %, without play " << 100.0 * no_play.event_spread()
                         << " %, solo " << 100.0 * solo.event_spread() << " %");
  REQUIRE(trailer.estimate.mass_kg.valid);
  REQUIRE(solo.estimate.mass_kg.valid);
  CHECK(std::abs(trailer.final_error()) > std::abs(solo.final_error()) + 0.03);
  CHECK(trailer.event_spread() > 2.0 * solo.event_spread());
  // the play is the cause: taken out, the combination is nearly as good as the solo tractor
  CHECK(no_play.event_spread() < 0.5 * trailer.event_spread());
  CHECK(std::abs(no_play.final_error()) < 0.02);
  CHECK(std::abs(solo.final_error()) < 0.02);
}

TEST_CASE("ritzen_shift: measure the speed sources (prints the figures of the docs)", "[.measure]") {
  // the thesis's C4-4: front wheels (ABS) against the transmission's output shaft
  for (const char* vehicle : {"vehicles/truck_4x2_19t.toml", "vehicles/tractor_6x2_trailer.toml"}) {
    for (const char* source : {"speed_source = 0", "speed_source = 1", "speed_source = 2"}) {
      wb::test::RitzenScenario s;
      s.vehicle = vehicle;
      s.payload_kg = std::string(vehicle).find("tractor") != std::string::npos ? 12000.0 : 11000.0;
      s.sensors = "preset = \"production\"";
      s.truth = "accessory_scale = 0";
      s.estimator = std::string("type = \"ritzen_shift\"\n") + source;
      const ShiftRun r = run_shift(s);
      WARN(vehicle << " production " << source << ": events " << r.diagnostics.events << " final "
                   << 100.0 * r.final_error() << " % spread " << 100.0 * r.event_spread() << " %");
    }
  }
}


