#include "estimators/rls_mff.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <complex>
#include <functional>

#include "core/error.hpp"
#include "core/units.hpp"
#include "estimators/low_pass_filter.hpp"
#include "tests/estimators/truck_signal_simulator.hpp"

using wb::RlsMff;
using wb::RlsMffOptions;
using wb::SignalId;
using wb::SignalSnapshot;
using wb::test::BusNoise;
using wb::test::TruckScript;
using wb::test::TruckSignalSimulator;

namespace {

constexpr double kMass = 19000.0;          // true mass [kg], the laden 4x2 truck
constexpr double kGradePct = 1.0;          // constant grade of the excitation run [%]
constexpr double kExcitationHz = 0.25;     // torque sine frequency [Hz]
constexpr double kExcitationAccel = 0.3;   // amplitude of the acceleration it causes [m/s²]
constexpr double kSpeed0 = 15.0;           // start speed [m/s]
constexpr int kGear = 4;

/// Drive in 4th gear on a 1 % grade with T_net = T0 + A·sin(2π·0.25 Hz·t): T0 holds 15 m/s, A gives
/// ±0.3 m/s² (persistent excitation of 1/m; the constant part identifies the grade term).
TruckScript excitation_script(const wb::NominalVehicle& truck) {
  TruckScript s;
  s.mass_kg = kMass;
  s.grade_rad = std::atan(kGradePct / 100.0);
  s.initial_speed_mps = kSpeed0;
  const double force_per_nm = truck.overall_ratio(kGear) * truck.driveline_efficiency(kGear) / truck.wheel_radius_m;
  const double resist = kMass * wb::kGravity * (truck.rolling_resistance_coeff * std::cos(s.grade_rad) + std::sin(s.grade_rad)) +
                        0.5 * truck.air_density_kgpm3 * truck.drag_area_m2 * kSpeed0 * kSpeed0;
  const double t0 = resist / force_per_nm;
  const double amplitude = kExcitationAccel * (kMass + truck.reflected_mass_kg(kGear)) / force_per_nm;
  s.net_torque_nm = [=](double t) { return t0 + amplitude * std::sin(2.0 * wb::kPi * kExcitationHz * t); };
  s.gear = [](double) { return kGear; };
  return s;
}

/// Runs the estimator on the simulated bus at the 10 ms tick for duration_s; calls observe(t) after
/// every update.
void run(RlsMff& est, TruckSignalSimulator& sim, SignalSnapshot& bus, double from_s, double to_s,
         const std::function<void(double)>& observe = [](double) {}) {
  for (auto k = static_cast<std::int64_t>(std::lround(from_s * 1000.0)) + 10;
       k <= static_cast<std::int64_t>(std::lround(to_s * 1000.0)); k += 10) {
    sim.advance_to(k, bus);
    const double t = static_cast<double>(k) * 1e-3;
    est.update(t, bus);
    observe(t);
  }
}

struct Errors {
  double final_mass_rel = 0.0;   // |m̂ − m|/m at the end
  double max_mass_rel = 0.0;     // over the scoring window
  double max_grade_rad = 0.0;    // max |θ̂ − θ| over the scoring window
  double rms_grade_rad = 0.0;    // RMS of θ̂ − θ over the scoring window (sampled at every update)
  bool valid_at_end = false;
};

/// Excitation run of `duration_s`, errors scored over its last `window_s`.
Errors excitation_run(RlsMff& est, const BusNoise& noise, double duration_s, double window_s) {
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  const TruckScript script = excitation_script(truck);
  TruckSignalSimulator sim(truck, script, noise);
  SignalSnapshot bus;
  Errors e;
  double sum2 = 0.0;
  int n = 0;
  std::uint64_t seen = est.diagnostics().accepted_updates;
  run(est, sim, bus, 0.0, duration_s, [&](double t) {
    if (t < duration_s - window_s) return;
    const wb::Estimate x = est.estimate();
    if (est.diagnostics().accepted_updates != seen) {
      seen = est.diagnostics().accepted_updates;
      sum2 += std::pow(x.grade_rad - script.grade_rad, 2);
      ++n;
    }
    e.max_mass_rel = std::max(e.max_mass_rel, std::abs(x.mass_kg - kMass) / kMass);
    e.max_grade_rad = std::max(e.max_grade_rad, std::abs(x.grade_rad - script.grade_rad));
  });
  e.rms_grade_rad = n > 0 ? std::sqrt(sum2 / n) : 0.0;
  e.final_mass_rel = std::abs(est.estimate().mass_kg - kMass) / kMass;
  e.valid_at_end = est.estimate().valid;
  return e;
}

/// Predicted steady-state σ of the relative mass error and of the grade error [rad] for the
/// excitation run (derivation in the test below), given P1 at the end of the run.
struct Prediction {
  double sigma_mass_rel = 0.0;
  double sigma_grade = 0.0;
  double s_e = 0.0;
  std::complex<double> hp;
};

Prediction predict(const wb::NominalVehicle& truck, const RlsMffOptions& options, const BusNoise& noise, double p1) {
  const double T = options.regression.speed_period_s;
  const double lambda2 = options.lambda_grade;
  const double g = wb::kGravity;
  const double theta1 = 1.0 / kMass;
  const double grade = std::atan(kGradePct / 100.0);
  const double theta2 = truck.rolling_resistance_coeff * std::cos(grade) + std::sin(grade);
  const double m_rot = truck.reflected_mass_kg(kGear);
  const double q_v = 1.0 / 256.0 * wb::kKmhToMps;
  const double var_v = noise.speed_sigma_mps * noise.speed_sigma_mps + q_v * q_v / 12.0;
  const double var_torque = noise.torque_sigma * noise.torque_sigma + 0.01 * 0.01 / 12.0;
  const double force_per_nm = truck.overall_ratio(kGear) / (truck.driveline_efficiency(kGear) * truck.wheel_radius_m);
  const double var_f = var_torque * std::pow(truck.reference_torque_nm * force_per_nm, 2) / 5.0;
  const double torque_gain2 = std::pow(theta1 / (1.0 + theta1 * m_rot), 2);

  const wb::LowPassFilter h(options.regression.filter_cutoff_hz, T);
  const double w = 2.0 * wb::kPi * kExcitationHz * T;
  const std::complex<double> z_inv = std::polar(1.0, -w);
  const std::complex<double> hp = (1.0 - z_inv) / (1.0 - lambda2 * z_inv);
  const double s_e = std::pow(h.calc_magnitude(kExcitationHz), 2) *
                     (var_v / (T * T) * std::norm(1.0 - z_inv) + torque_gain2 * var_f);
  const double var_eps1 = p1 * std::norm(hp) * s_e / (2.0 * hp.real());
  const double sigma_mass_rel = kMass * std::sqrt(var_eps1);

  // impulse responses of S'·H·(1 − z⁻¹) and S'·H
  wb::LowPassFilter hc(options.regression.filter_cutoff_hz, T), hd(options.regression.filter_cutoff_hz, T);
  hc.reset(0.0);
  hd.reset(0.0);
  double sc = 0.0, sd = 0.0, sum_c2 = 0.0, sum_d2 = 0.0;
  for (int n = 0; n < 5000; ++n) {
    const double c_in = (n == 0 ? 1.0 : 0.0) - (n == 1 ? 1.0 : 0.0);
    sc = lambda2 * sc + (1.0 - lambda2) * hc.step(c_in);
    sd = lambda2 * sd + (1.0 - lambda2) * hd.step(n == 0 ? 1.0 : 0.0);
    sum_c2 += sc * sc;
    sum_d2 += sd * sd;
  }
  const double var_eps2 = var_v / (g * g * T * T) * sum_c2 + torque_gain2 * var_f / (g * g) * sum_d2 +
                          std::pow(theta2 / theta1, 2) * var_eps1;
  // dθ/dθ2 = 1/(√(1 + C_r²)·cos(θ + atan C_r)) ≈ 1.0000 here
  const double sigma_grade = std::sqrt(var_eps2) /
                             (std::sqrt(1.0 + std::pow(truck.rolling_resistance_coeff, 2)) *
                              std::cos(grade + std::atan(truck.rolling_resistance_coeff)));

  return Prediction{sigma_mass_rel, sigma_grade, s_e, hp};
}

}  // namespace

TEST_CASE("RlsMff: construction and defaults", "[rls_mff]") {
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  RlsMff est("mff", truck, RlsMffOptions{});
  CHECK(est.name() == "mff");
  CHECK(est.estimate().mass_kg == Approx(13250.0));
  CHECK(est.estimate().grade_rad == Approx(0.0).margin(1e-15));
  CHECK_FALSE(est.estimate().valid);
  CHECK(est.options().initial_mass_kg == Approx(13250.0));
  CHECK(est.diagnostics().accepted_updates == 0);
}

TEST_CASE("RlsMff: invalid options throw", "[rls_mff]") {
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  const auto make = [&](auto edit) {
    RlsMffOptions o;
    edit(o);
    return RlsMff("x", truck, o);
  };
  CHECK_THROWS_AS(make([](RlsMffOptions& o) { o.lambda_mass = 0.0; }), wb::InternalError);
  CHECK_THROWS_AS(make([](RlsMffOptions& o) { o.lambda_grade = 1.1; }), wb::InternalError);
  CHECK_THROWS_AS(make([](RlsMffOptions& o) { o.p0_inv_mass = -1e-9; }), wb::InternalError);
  CHECK_THROWS_AS(make([](RlsMffOptions& o) { o.p0_grade_term = 1.0; }), wb::InternalError);  // > p_max
  CHECK_THROWS_AS(make([](RlsMffOptions& o) { o.initial_mass_kg = std::nan(""); }), wb::InternalError);
  CHECK_THROWS_AS(make([](RlsMffOptions& o) { o.regression.filter_cutoff_hz = 6.0; }), wb::InternalError);
}

TEST_CASE("RlsMff: noise-free bus recovers mass and grade", "[rls_mff]") {
  // Quantisation only (1/256 km/h, 1 % torque). Issue requirement: mass within 0.5 %, grade 0.05°.
  // 900 s: the decoupled mass term converges like n^-r before forgetting takes over (see
  // rls_mff.hpp); here r ≈ Re(HP)·var(φ1)/E[φ1²] ≈ 0.93·1.6e7/2.6e7 ≈ 0.57.
  RlsMff est("mff", wb::test::truck_4x2_19t(), RlsMffOptions{});
  const Errors e = excitation_run(est, BusNoise{}, /* duration_s = */ 900.0, /* window_s = */ 60.0);
  INFO("mass error " << 100.0 * e.max_mass_rel << " %, grade error " << e.max_grade_rad / wb::kDegToRad << " deg");
  CHECK(e.max_mass_rel < 0.005);
  CHECK(e.max_grade_rad < 0.05 * wb::kDegToRad);
  CHECK(e.valid_at_end);
  CHECK(est.diagnostics().mass_projections == 0);
  CHECK(est.diagnostics().p_clamps_inv_mass == 0);
}

TEST_CASE("RlsMff: error with the default bus noise stays within the derived bound", "[rls_mff]") {
  // Derivation of the tolerance (steady state, small errors, linearised; ω = 2π·f_e·T, T = 0.1 s).
  //
  // Noise entering the equation error per update k (with â a-priori, see rls_mff.hpp):
  //   e_k = H[(n_v,k − n_v,k−1)/T] − θ1/(1 + θ1·m_rot)·H[n_F,k]
  //   n_v  wheel-speed noise, white per frame, σ_v² = 0.02² + q_v²/12, q_v = (1/256)/3.6 m/s
  //   n_F  interval-mean drive-force noise, σ_F² ≈ (σ_T²·T_ref²·(i·η/r)²)/5, σ_T² = 0.01² + 0.01²/12
  //        (5 torque frames per interval; the 1/η factor of negative torque taken as the worst case)
  // Its spectral density at the excitation frequency:
  //   S_e = |H(f_e)|²·[σ_v²/T²·|1 − e^{−jω}|² + (θ1/(1 + θ1·m_rot))²·σ_F²]
  // Grade term: with P2 at its steady state (1 − λ2)/g², θ̂2's error is an exponential smoother of
  // the noise, ε2 = −(1/g)·S'[e], S'(z) = (1 − λ2)/(1 − λ2·z⁻¹); so
  //   var(ε2) = σ_v²/(g²T²)·Σ c_n² + (θ1/(1+θ1 m_rot))²·σ_F²/g²·Σ d_n² + (θ2/θ1)²·var(ε1)
  // with c, d the impulse responses of S'·H·(1 − z⁻¹) and S'·H (computed below with the real
  // filter), and the last term the slow mass error the grade term absorbs (E[φ1] = m·g·θ2).
  // Mass term: the fast θ2 removes the slow part of e before θ1 sees it: θ1's error signal is
  // HP[e], HP(z) = 1 − z⁻¹·S'(z) = (1 − z⁻¹)/(1 − λ2·z⁻¹). Only the sinusoidal part of φ1 (power
  // Φ²/2) correlates with HP[φ1] (gain Re HP(f_e)), while P1 ≈ (1 − λ1)/E[φ1²] counts all of φ1.
  // The linearised θ1 recursion ε1 ← (1 − P1·Re(HP)·Φ²/2)·ε1 + P1·φ1·HP[e] then has
  //   var(ε1) = P1·|HP(f_e)|²·S_e/(2·Re HP(f_e)),
  // which for HP = 1 and white noise is the textbook (1 − λ)/(1 + λ)·σ_e²/E[φ²]. P1 is read from the
  // estimator at the end of the run (it does not depend on the noise). Relative mass error σ = m·σ_ε1.
  // Assertions, against the noise-free run of the same script (quantisation and transient floor):
  // - mass, one value at the end (the mass error is correlated over ~1/((1−λ1)·r) ≈ 180 s, longer
  //   than the window): |error| ≤ floor + 4σ (two-sided P ≈ 6e-5);
  // - grade, RMS over the last 60 s (600 updates, N_eff ≥ 600/39 ≥ 15 independent values, so the
  //   RMS has a relative sampling σ ≤ 1/√(2·15) = 0.18): rms ≤ floor_rms + σ·(1 + 4·0.18);
  // - grade, max over the window: by the union bound P(max |z| > 5) ≤ 600·5.7e-7 = 3.4e-4:
  //   max ≤ floor_max + 5σ.
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  const RlsMffOptions options;
  const BusNoise noise{/* speed_sigma_mps = */ 0.02, /* torque_sigma = */ 0.01, /* seed = */ 2024};
  constexpr double kDuration = 900.0, kWindow = 60.0;

  RlsMff clean_est("clean", truck, options);
  const Errors floor = excitation_run(clean_est, BusNoise{}, kDuration, kWindow);
  RlsMff noisy_est("noisy", truck, options);
  const Errors noisy = excitation_run(noisy_est, noise, kDuration, kWindow);

  const Prediction pred = predict(truck, options, noise, noisy_est.diagnostics().p_inv_mass);
  const double sigma_mass_rel = pred.sigma_mass_rel, sigma_grade = pred.sigma_grade;
  INFO("P1 = " << noisy_est.diagnostics().p_inv_mass << " 1/N², S_e = " << pred.s_e << " (m/s²)², HP = " << pred.hp);
  INFO("predicted σ: mass " << 100.0 * sigma_mass_rel << " %, grade " << sigma_grade / wb::kDegToRad << " deg");
  INFO("noise-free: mass " << 100.0 * floor.final_mass_rel << " %, grade " << floor.max_grade_rad / wb::kDegToRad
                           << " deg (max over " << kWindow << " s)");
  INFO("noisy:      mass " << 100.0 * noisy.final_mass_rel << " %, grade " << noisy.max_grade_rad / wb::kDegToRad
                           << " deg (max over " << kWindow << " s)");
  CHECK(noisy.final_mass_rel <= floor.final_mass_rel + 4.0 * sigma_mass_rel);
  CHECK(noisy.rms_grade_rad <= floor.rms_grade_rad + (1.0 + 4.0 * 0.18) * sigma_grade);
  CHECK(noisy.max_grade_rad <= floor.max_grade_rad + 5.0 * sigma_grade);
  CHECK(noisy.valid_at_end);
  // The prediction is not vacuous: the bound is tight enough to mean something.
  CHECK(sigma_mass_rel < 0.01);
  CHECK(sigma_grade < 0.2 * wb::kDegToRad);
  WARN("rls_mff default noise: predicted sigma mass " << 100.0 * sigma_mass_rel << " %, grade "
       << sigma_grade / wb::kDegToRad << " deg; observed mass " << 100.0 * noisy.final_mass_rel << " %, grade max "
       << noisy.max_grade_rad / wb::kDegToRad << " deg, rms " << noisy.rms_grade_rad / wb::kDegToRad << " deg; floor mass " << 100.0 * floor.final_mass_rel << " %, grade "
       << floor.max_grade_rad / wb::kDegToRad << " deg");
}

TEST_CASE("RlsMff: the noise prediction against an ensemble of seeds", "[.][validation][rls_mff]") {
  // Hidden (run with "[validation]"): checks the derivation itself, RMS over seeds vs prediction.
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  const RlsMffOptions options;
  RlsMff clean("clean", truck, options);
  const Errors floor = excitation_run(clean, BusNoise{}, 900.0, 60.0);
  const double clean_mass = clean.estimate().mass_kg;
  double sum_m2 = 0.0, sum_g2 = 0.0, p1 = 0.0, bias_sum = 0.0;
  constexpr int kSeeds = 24;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    RlsMff est("noisy", truck, options);
    const Errors e = excitation_run(est, BusNoise{0.02, 0.01, static_cast<std::uint64_t>(seed)}, 900.0, 60.0);
    sum_m2 += std::pow((est.estimate().mass_kg - clean_mass) / kMass, 2);
    bias_sum += (est.estimate().mass_kg - clean_mass) / kMass;
    sum_g2 += e.rms_grade_rad * e.rms_grade_rad;
    p1 = est.diagnostics().p_inv_mass;
  }
  const Prediction pred = predict(truck, options, BusNoise{0.02, 0.01, 1}, p1);
  WARN("mean relative mass error (noisy − noise-free) " << 100.0 * bias_sum / kSeeds << " %");
  WARN("ensemble of " << kSeeds << ": mass rms " << 100.0 * std::sqrt(sum_m2 / kSeeds) << " % (predicted "
       << 100.0 * pred.sigma_mass_rel << " %), grade rms " << std::sqrt(sum_g2 / kSeeds) / wb::kDegToRad
       << " deg (predicted " << pred.sigma_grade / wb::kDegToRad << " deg, floor rms "
       << floor.rms_grade_rad / wb::kDegToRad << ")");
  CHECK(std::sqrt(sum_m2 / kSeeds) < 2.0 * pred.sigma_mass_rel);
  CHECK(std::sqrt(sum_m2 / kSeeds) > 0.5 * pred.sigma_mass_rel);
  CHECK(std::abs(bias_sum / kSeeds) < 4.0 * pred.sigma_mass_rel / std::sqrt(kSeeds));  // no noise-induced bias
}

TEST_CASE("RlsMff: braking, clutch and neutral hold the estimate", "[rls_mff]") {
  // Events start just after a wheel-speed frame (.x03) so the first disturbed interval is clear.
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  TruckScript script = excitation_script(truck);
  const auto in = [](double t, double a, double b) { return t >= a && t < b; };
  script.brake_force_n = [in](double t) { return in(t, 300.004, 305.004) ? 10000.0 : 0.0; };
  script.clutch = [in](double t) { return in(t, 320.004, 323.004); };
  script.gear = [in](double t) { return in(t, 340.004, 341.504) ? 0 : kGear; };
  TruckSignalSimulator sim(truck, script, BusNoise{});
  SignalSnapshot bus;
  RlsMff est("mff", truck, RlsMffOptions{});
  run(est, sim, bus, 0.0, 300.0);
  const double hold_settle = est.options().regression.shift_hold_s + est.options().regression.settle_s;
  struct Window {
    double from, to;  // no update may happen in [from, to]
  };
  // brake: from its first frame to the end of braking + one interval + settle; clutch and neutral:
  // + the hold after the clutch release / gear change as well.
  const Window windows[] = {{300.005, 305.003 + 0.1 + est.options().regression.settle_s - 0.02},
                            {320.005, 323.005 + hold_settle - 0.02},
                            {340.005, 341.505 + hold_settle - 0.02}};
  for (const Window& w : windows) {
    run(est, sim, bus, sim.t_s(), w.from + 0.01);
    const wb::Estimate held = est.estimate();
    const std::uint64_t updates = est.diagnostics().accepted_updates;
    run(est, sim, bus, sim.t_s(), w.to, [&](double t) {
      INFO("t = " << t);
      REQUIRE(est.diagnostics().accepted_updates == updates);
      REQUIRE(est.estimate().mass_kg == held.mass_kg);
      REQUIRE(est.estimate().grade_rad == held.grade_rad);
    });
    run(est, sim, bus, sim.t_s(), w.to + 1.0);
    CHECK(est.diagnostics().accepted_updates > updates);  // and it resumes
  }
  // Not corrupted: close to the truth after the events (brake force never entered the regression).
  run(est, sim, bus, sim.t_s(), 400.0);
  CHECK(std::abs(est.estimate().mass_kg - kMass) / kMass < 0.02);
  CHECK(std::abs(est.estimate().grade_rad - script.grade_rad) < 0.05 * wb::kDegToRad);
}

TEST_CASE("RlsMff: NaN and missing signals do not corrupt the estimate", "[rls_mff]") {
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  SECTION("NaN frames of every signal the estimator reads") {
    TruckScript script = excitation_script(truck);
    script.nan_frame = [](SignalId id, double t) {
      const double phase = std::fmod(t, 50.0);  // every 50 s one signal goes NaN for 1.5 s
      const auto i = static_cast<int>(std::fmod(std::floor(t / 50.0), 6.0));
      const SignalId ids[] = {SignalId::kWheelSpeed,  SignalId::kActualEngineTorque, SignalId::kNominalFrictionTorque,
                              SignalId::kCurrentGear, SignalId::kBrakeSwitch,        SignalId::kClutchSwitch};
      return t > 100.0 && phase > 20.0 && phase < 21.5 && id == ids[i];
    };
    TruckSignalSimulator sim(truck, script, BusNoise{});
    SignalSnapshot bus;
    RlsMff est("mff", truck, RlsMffOptions{});
    run(est, sim, bus, 0.0, 900.0, [&](double) {
      REQUIRE(std::isfinite(est.estimate().mass_kg));
      REQUIRE(std::isfinite(est.estimate().grade_rad));
    });
    CHECK(std::abs(est.estimate().mass_kg - kMass) / kMass < 0.005);
    CHECK(est.estimate().valid);
  }
  SECTION("a signal that is never received: no update, the initial estimate stays") {
    for (const SignalId missing : {SignalId::kWheelSpeed, SignalId::kActualEngineTorque, SignalId::kNominalFrictionTorque,
                                   SignalId::kCurrentGear, SignalId::kBrakeSwitch, SignalId::kClutchSwitch}) {
      INFO("missing " << wb::signal_name(missing));
      TruckScript script = excitation_script(truck);
      script.drop_frame = [missing](SignalId id, double) { return id == missing; };
      TruckSignalSimulator sim(truck, script, BusNoise{});
      SignalSnapshot bus;
      RlsMff est("mff", truck, RlsMffOptions{});
      run(est, sim, bus, 0.0, 60.0);
      CHECK(est.diagnostics().accepted_updates == 0);
      CHECK(est.estimate().mass_kg == Approx(13250.0));
      CHECK_FALSE(est.estimate().valid);
    }
  }
  SECTION("an empty bus") {
    RlsMff est("mff", truck, RlsMffOptions{});
    const SignalSnapshot empty;
    for (int k = 1; k <= 1000; ++k) est.update(0.01 * k, empty);
    CHECK(est.estimate().mass_kg == Approx(13250.0));
    CHECK(est.diagnostics().samples == 0);
  }
}

TEST_CASE("RlsMff: update() is cheap", "[rls_mff][performance]") {
  // Figures for the report; the bounds are loose so a loaded CI machine does not fail the test.
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  TruckSignalSimulator sim(truck, excitation_script(truck), BusNoise{0.02, 0.01, 3});
  SignalSnapshot bus;
  RlsMff est("mff", truck, RlsMffOptions{});
  using Clock = std::chrono::steady_clock;
  Clock::duration in_update{}, in_speed_ticks{};
  std::int64_t ticks = 0, speed_ticks = 0;
  for (std::int64_t k = 10; k <= 300000; k += 10) {
    const std::uint64_t n_speed = bus.get(SignalId::kWheelSpeed).count;
    sim.advance_to(k, bus);
    const auto t0 = Clock::now();
    est.update(static_cast<double>(k) * 1e-3, bus);
    const auto spent = Clock::now() - t0;
    in_update += spent;
    ++ticks;
    if (bus.get(SignalId::kWheelSpeed).count != n_speed) {
      in_speed_ticks += spent;
      ++speed_ticks;
    }
  }
  const auto ns = [](Clock::duration d) { return std::chrono::duration<double, std::nano>(d).count(); };
  const double per_tick_ns = ns(in_update) / static_cast<double>(ticks);
  const double per_speed_ns = ns(in_speed_ticks) / static_cast<double>(speed_ticks);
  // the no-new-speed path: the same snapshot again
  constexpr int kRepeat = 1000000;
  const auto t0 = Clock::now();
  for (int i = 0; i < kRepeat; ++i) est.update(300.0 + 1e-6 * i, bus);
  const double idle_ns = std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / kRepeat;
  WARN("rls_mff update(): " << per_tick_ns << " ns per 10 ms tick on average, " << per_speed_ns
                             << " ns on a tick with a new wheel-speed frame (both incl. clock reads), " << idle_ns
                             << " ns when nothing changed; accepted updates " << est.diagnostics().accepted_updates);
  CHECK(idle_ns < 200.0);
  CHECK(per_speed_ns < 5000.0);
}
