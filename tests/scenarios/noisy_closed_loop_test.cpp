// The noise check of rls_mff through the real signal path: LongitudinalPlant → Sensors + J1939Bus →
// J1939Decoder → RlsMff, wired in the order of run_closed_loop (scenarios/closed_loop_runner.hpp),
// on the shipped truck_udds_hdv scenario with the default sensor noise, over an ensemble of seeds.
// The unit test (tests/estimators/rls_mff_test.cpp) derives the same prediction against a
// synthetic simulator and a single excitation frequency; here the excitation is the UDDS drive,
// broadband and gated, so the prediction is taken along the run's own updates (see below).

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/units.hpp"
#include "estimators/low_pass_filter.hpp"
#include "estimators/rls_mff.hpp"
#include "scenarios/closed_loop_runner.hpp"
#include "scenarios/scenario_loader.hpp"
#include "tests/support/temp_dir.hpp"

namespace wb {
namespace {

/// What rls_mff saw at one accepted update.
struct UpdateRecord {
  std::uint64_t sample = 0;  // index of the regression sample (one per 100 ms wheel-speed interval)
  double phi1 = 0.0;         // φ1 [N]
  Eigen::Matrix2d p;         // P after the update (clamped)
  int gear = 0;              // gear engaged
};

/// One closed-loop run, estimator internals kept.
struct RecordedRun {
  double true_mass_kg = 0.0;
  double final_mass_kg = 0.0;
  bool valid_at_end = false;
  RlsMffDiagnostics diagnostics;
  RlsMffOptions options;
  std::vector<UpdateRecord> updates;
};

/// One run of the scenario's single rls_mff, observed after each of its accepted updates.
RecordedRun run_recorded(const ScenarioSpec& scenario) {
  REQUIRE(scenario.estimators.size() == 1);
  RecordedRun run;
  std::uint64_t seen = 0;
  const std::size_t gear = message_catalog(scenario.vehicle.catalog).signals().find(bus_signal::kCurrentGear);
  RunSinks sinks;
  sinks.after_update = [&](std::size_t, const Estimator& estimator, const SignalSnapshot& snapshot) {
    const auto& mff = dynamic_cast<const RlsMff&>(estimator);
    run.options = mff.options();
    run.diagnostics = mff.diagnostics();
    run.final_mass_kg = mff.estimate().mass_kg.value;
    run.valid_at_end = mff.estimate().mass_kg.valid;
    const RlsMffDiagnostics& d = run.diagnostics;
    if (d.accepted_updates == seen) return;
    seen = d.accepted_updates;
    UpdateRecord u;
    u.sample = d.samples;
    u.phi1 = d.phi_inv_mass;
    const double p12 = d.p_correlation * std::sqrt(d.p_inv_mass * d.p_grade_term);
    u.p << d.p_inv_mass, p12, p12, d.p_grade_term;
    u.gear = static_cast<int>(std::lround(snapshot.value(gear)));
    run.updates.push_back(u);
  };
  const RunResult result = run_closed_loop(scenario, sinks);
  REQUIRE(result.ok);
  run.true_mass_kg = result.true_mass_kg;
  return run;
}

/// The noise model of the unit test's derivation, per regression sample (white inputs):
///   e_k = H[(n_v,k − n_v,k−1)/T] − θ1/(1 + θ1·m_rot)·H[n_F,k]
///   σ_v² = σ_speed² + q_v²/12, q_v = (1/256)/3.6 m/s;  σ_F² = σ_T²·T_ref²·(i/(η·r))²/5,
///   σ_T² = σ_torque² + 0.01²/12 (5 torque frames per interval, 1/η of negative torque as worst case).
/// Its autocovariance at a lag of L samples, between updates in gears g_k and g_j:
///   R_e(L) = σ_v²/T²·Σ_n hd_n·hd_{n+L} + G_k·G_j·Σ_n h_n·h_{n+L},   G = θ1/(1 + θ1·m_rot)·σ_F,
/// with h, hd the impulse responses of H and H·(1 − z⁻¹) (the real filter). Its lag-0 value is the
/// equation-error variance σ_e² of the unit test (the integral of its S_e over frequency).
class EquationNoise {
 public:
  static constexpr int kMaxLag = 60;  // H (1 Hz at 10 Hz) has decayed to < 1e-6 by then

  EquationNoise(const NominalVehicle& vehicle, const RlsMffOptions& options, const SensorOptions& sensors,
                double mass_kg)
      : vehicle_(vehicle), theta1_(1.0 / mass_kg) {
    const double T = options.regression.speed_period_s;
    const double q_v = 1.0 / 256.0 * kKmhToMps;
    var_v_ = sensors.model(SensorQuantity::kWheelSpeed).sigma * sensors.model(SensorQuantity::kWheelSpeed).sigma + q_v * q_v / 12.0;
    var_torque_ = sensors.model(SensorQuantity::kActualEngineTorque).sigma * sensors.model(SensorQuantity::kActualEngineTorque).sigma + 0.01 * 0.01 / 12.0;
    LowPassFilter h(options.regression.filter_cutoff_hz, T), hd(options.regression.filter_cutoff_hz, T);
    h.reset(0.0);
    hd.reset(0.0);
    constexpr int kTaps = 400;
    std::vector<double> ih(kTaps), ihd(kTaps);
    for (int n = 0; n < kTaps; ++n) {
      ih[static_cast<std::size_t>(n)] = h.step(n == 0 ? 1.0 : 0.0);
      ihd[static_cast<std::size_t>(n)] = hd.step((n == 0 ? 1.0 : 0.0) - (n == 1 ? 1.0 : 0.0)) / T;
    }
    for (int lag = 0; lag <= kMaxLag; ++lag) {
      double rh = 0.0, rhd = 0.0;
      for (int n = 0; n + lag < kTaps; ++n) {
        rh += ih[static_cast<std::size_t>(n)] * ih[static_cast<std::size_t>(n + lag)];
        rhd += ihd[static_cast<std::size_t>(n)] * ihd[static_cast<std::size_t>(n + lag)];
      }
      r_h_[static_cast<std::size_t>(lag)] = rh;
      r_hd_[static_cast<std::size_t>(lag)] = rhd;
    }
  }

  /// G of `gear` [m/s² per unit of normalised torque noise].
  double torque_gain(int gear) const {
    const double force_per_nm = vehicle_.overall_ratio(gear) / (vehicle_.driveline_efficiency(gear) * vehicle_.wheel_radius_m);
    const double sigma_f = std::sqrt(var_torque_ / 5.0) * vehicle_.reference_torque_nm * force_per_nm;
    return theta1_ / (1.0 + theta1_ * vehicle_.reflected_mass_kg(gear)) * sigma_f;
  }
  /// R_e at `lag` samples between updates in gears a and b [(m/s²)²].
  double calc_covariance(std::uint64_t lag, int gear_a, int gear_b) const {
    if (lag > static_cast<std::uint64_t>(kMaxLag)) return 0.0;
    const auto l = static_cast<std::size_t>(lag);
    return var_v_ * r_hd_[l] + torque_gain(gear_a) * torque_gain(gear_b) * r_h_[l];
  }
  /// The speed part of σ_e² [(m/s²)²].
  double speed_variance() const { return var_v_ * r_hd_[0]; }

 private:
  const NominalVehicle& vehicle_;
  double theta1_;
  double var_v_ = 0.0;
  double var_torque_ = 0.0;
  std::array<double, kMaxLag + 1> r_h_{};
  std::array<double, kMaxLag + 1> r_hd_{};
};

/// Predicted variance of θ̂1 at the end of a run [1/kg²], linearised along the run's own updates.
/// θ̂ += K_k·(y_k − φ_kᵀ·θ̂), K_k = P_k·φ_k (P_k after update k; the clamp, applied after K is
/// formed, is ignored), and y_k − φ_k(θ̂)ᵀ·θ̂ = e_k − φ̃_kᵀ·ε with φ̃ = φ/(1 + θ1·m_rot) (φ1 holds
/// θ̂ through the a-priori inertia term, rls_mff.hpp). So ε_k = (I − K_k·φ̃_kᵀ)·ε_{k−1} + K_k·e_k and
/// the final ε1 = Σ_k c_k·e_k, c_k = r_k·K_k, r_N = [1 0], r_{k−1} = r_k·(I − K_k·φ̃_kᵀ);
///   var(ε1) = Σ_k Σ_j c_k·c_j·R_e(s_k − s_j)   (s the sample index: the filters run across gaps).
/// For stationary white e this reduces to the textbook (1 − λ)/(1 + λ)·σ_e²/E[φ²] ≈ σ_e²·P11/2, and
/// for the unit test's sinusoid to its P11·|HP|²·S_e/2; the initial error's weight r_0 is < 1e-20.
/// `white_sigma2`, if set: the same with e white of that variance (no colouring), for comparison.
double predict_inv_mass_variance(const RecordedRun& run, const NominalVehicle& vehicle, const EquationNoise& noise,
                                 double* white_sigma2 = nullptr) {
  const std::size_t n = run.updates.size();
  const double theta1 = 1.0 / run.true_mass_kg;
  std::vector<double> c(n);
  Eigen::RowVector2d r(1.0, 0.0);
  for (std::size_t i = n; i-- > 0;) {
    const UpdateRecord& u = run.updates[i];
    const Eigen::Vector2d phi(u.phi1, -kGravity);
    const Eigen::Vector2d k_gain = u.p * phi;
    c[i] = r * k_gain;
    r -= c[i] * phi.transpose() / (1.0 + theta1 * vehicle.reflected_mass_kg(u.gear));
  }
  double var = 0.0, white = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const UpdateRecord& a = run.updates[i];
    var += c[i] * c[i] * noise.calc_covariance(0, a.gear, a.gear);
    white += c[i] * c[i];
    for (std::size_t j = i; j-- > 0;) {
      const UpdateRecord& b = run.updates[j];
      const std::uint64_t lag = a.sample - b.sample;
      if (lag > static_cast<std::uint64_t>(EquationNoise::kMaxLag)) break;
      var += 2.0 * c[i] * c[j] * noise.calc_covariance(lag, a.gear, b.gear);
    }
  }
  if (white_sigma2) *white_sigma2 = white;
  return var;
}

}  // namespace

TEST_CASE("rls_mff on the UDDS closed loop: the mass error spread over seeds matches its prediction",
          "[scenarios][rls_mff][noise]") {
  // Ensemble of kSeeds runs of truck_udds_hdv (1060 s, default sensor noise: 0.02 m/s wheel speed,
  // 1 % torque), against the noise-free run (the same scenario, noise σ = 0: quantisation, model
  // and transient error, the deterministic floor) which is subtracted: d_i = (m̂_i − m̂_0)/m.
  // Prediction per seed: σ_i = m·√var(ε1) from predict_inv_mass_variance (the estimator's own P and
  // regressors, the unit test's noise model). The seeds' noise streams are independent, so under
  // the derivation X = Σ d_i²/σ_i² is χ² with kSeeds degrees of freedom and
  // Z = Σ d_i/√(Σ σ_i²) is standard normal. Bounds, each with false-alarm probability 0.1 %:
  //   χ²_8: P(X < 0.857) = 0.001, P(X > 26.12) = 0.001 (RMS ratio √(X/8) in [0.33, 1.81]);
  //   |Z| ≤ 3.29 (two-sided 0.1 %): no bias beyond the standard error of the mean.
  // Total false-alarm probability of the test ≤ 0.3 %. (With 8 seeds the RMS is known to ±25 %,
  // 1σ; a derivation off by 2× would fail the upper bound with probability ≈ 0.5, by 3× surely.)
  // Measured (Release): predicted σ 1.13 % for every seed (P11 = 3.2e-10 1/N², σ_e = 0.044 m/s²);
  // seeds 1001–1008: RMS 1.44 %, X = 13.1, mean +0.67 % (Z = 1.69). Validation ensembles (not run
  // here): seeds 1001–1064 RMS 1.15 %, mean +0.30 % (Z = 2.16); seeds 2001–2256 RMS 1.06 %, mean
  // +0.12 % (Z = 1.64). Pooled 320: RMS 1.08 % (0.95 of the prediction), mean +0.15 % ± 0.06 %: a
  // possible noise-induced bias of ≈ 0.1σ of one run, not resolved, far inside the bound above.
  // For comparison, the stationary shortcuts with the same σ_e and final P11: m·σ_e·√P11 = 1.47 %
  // (≈ √2 too high: it leaves out the 1/(1 + λ1) of forgetting), m·σ_e·√(P11/2) = 1.04 %.
  constexpr int kSeeds = 8;
  constexpr double kChi2Low = 0.857, kChi2High = 26.12, kZ = 3.29;

  ScenarioSpec scenario = load_scenario(test::library_dir() + "/truck_udds_hdv_textbook.toml");
  const NominalVehicle nominal = nominal_vehicle(scenario.vehicle);
  const SensorOptions noisy_sensors = scenario.sensors;
  REQUIRE(noisy_sensors.model(SensorQuantity::kWheelSpeed).sigma == 0.02);  // the defaults the derivation is about
  REQUIRE(noisy_sensors.model(SensorQuantity::kActualEngineTorque).sigma == 0.01);

  ScenarioSpec clean = scenario;
  clean.sensors.model(SensorQuantity::kWheelSpeed).sigma = 0.0;
  clean.sensors.model(SensorQuantity::kEngineSpeed).sigma = 0.0;
  clean.sensors.model(SensorQuantity::kActualEngineTorque).sigma = 0.0;
  const RecordedRun floor_run = run_recorded(clean);
  const double m = floor_run.true_mass_kg;
  const EquationNoise noise(nominal, floor_run.options, noisy_sensors, m);

  double chi2 = 0.0, sum_d = 0.0, sum_var = 0.0, sum_d2 = 0.0, sum_p11 = 0.0, sum_white = 0.0;
  std::uint64_t p_clamps = 0, projections = 0, p_losses = 0;
  for (int i = 1; i <= kSeeds; ++i) {
    scenario.seed = static_cast<std::uint64_t>(1000 + i);
    const RecordedRun run = run_recorded(scenario);
    REQUIRE(run.valid_at_end);
    double white = 0.0;
    const double var_rel = m * m * predict_inv_mass_variance(run, nominal, noise, &white);
    const double d = (run.final_mass_kg - floor_run.final_mass_kg) / m;
    chi2 += d * d / var_rel;
    sum_d += d;
    sum_d2 += d * d;
    sum_var += var_rel;
    sum_p11 += run.diagnostics.p_inv_mass;
    sum_white += white;
    p_clamps += run.diagnostics.p_clamps_inv_mass;
    projections += run.diagnostics.mass_projections;
    p_losses += run.diagnostics.p_losses;
    UNSCOPED_INFO("seed " << scenario.seed << ": d = " << 100.0 * d << " %, predicted σ " << 100.0 * std::sqrt(var_rel)
                          << " %, P11 " << run.diagnostics.p_inv_mass << ", updates " << run.updates.size());
  }
  const double n = kSeeds;
  const double sigma_pred = std::sqrt(sum_var / n);
  const double rms = std::sqrt(sum_d2 / n);
  const double z = sum_d / std::sqrt(sum_var);
  const double p11 = sum_p11 / n;
  const double sigma_e2 = noise.calc_covariance(0, 6, 6);  // σ_e² in a typical (6th) gear
  WARN("rls_mff UDDS ensemble of " << kSeeds << ": observed RMS " << 100.0 * rms << " %, predicted σ "
       << 100.0 * sigma_pred << " %, X = " << chi2 << " in [" << kChi2Low << ", " << kChi2High << "], mean "
       << 100.0 * sum_d / n << " % (Z = " << z << "); noise-free final error "
       << 100.0 * (floor_run.final_mass_kg - m) / m << " %");
  WARN("  σ_e = " << std::sqrt(sigma_e2) << " m/s² (speed part " << std::sqrt(noise.speed_variance()) << ", torque gain 6th "
       << noise.torque_gain(6) << ", 1st " << noise.torque_gain(1) << "), P11 = " << p11 << " 1/N²: m·σ_e·√P11 = "
       << 100.0 * m * std::sqrt(sigma_e2 * p11) << " %, m·σ_e·√(P11/2) = " << 100.0 * m * std::sqrt(sigma_e2 * p11 / 2.0)
       << " %, white-noise propagation m·σ_e·√(Σc²) = " << 100.0 * m * std::sqrt(sigma_e2 * sum_white / n) << " %");
  WARN("  P11 clamps " << p_clamps << ", mass projections " << projections << ", P losses " << p_losses);
  CHECK(chi2 > kChi2Low);
  CHECK(chi2 < kChi2High);
  CHECK(std::abs(z) < kZ);
  // The prediction is not vacuous (a mass σ of a few 0.1 % on this run).
  CHECK(sigma_pred < 0.02);
  CHECK(floor_run.valid_at_end);
}

}  // namespace wb
