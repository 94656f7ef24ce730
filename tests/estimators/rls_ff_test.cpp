// rls_ff ([Shuttle 2024] eq. 3.12–3.13, λ = 0.995): MassRls registered with forgetting. Its class
// is tested in rls_test.cpp (registry, options, robustness, the noise-free textbook run with λ =
// 0.995 beside λ = 1); here the thesis's claim C6 — accurate at first, then drifting to unphysical
// masses under model error — and its cure by covariance bounds, and the production band.

#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "core/units.hpp"
#include "can/message_catalog.hpp"
#include "estimators/mass_rls.hpp"
#include "scenarios/scenario.hpp"
#include "scenarios/scenario_loader.hpp"
#include "tests/estimators/mass_error_model.hpp"
#include "tests/estimators/shuttle_drive.hpp"

namespace wb {
namespace {

constexpr double kTrueMassKg = test::kShuttleUnladenKg + 210.0;  // 3910 kg
constexpr double kP0 = 1000.0 * test::kShuttleTorqueFormScale;    // P(0) in the force form [s⁴/m²]

/// The anti-windup bound of the test, torque form: p_max = (1 − λ)/φ_min²/c² with φ_min = 0.2 m/s²:
/// forgetting may not widen P beyond what a steady regressor of 0.2 m/s² keeps it at (0.125 s⁴/m²).
const double kPMaxTorqueForm = (1.0 - 0.995) / (0.2 * 0.2) / test::kShuttleTorqueFormScale;

}  // namespace

TEST_CASE("rls_ff: under model error it drifts to unphysical masses where cruising leaves φ near 0, and "
          "covariance bounds hold it (claim C6)",
          "[rls_ff]") {
  // The thesis: rls_ff "diverges" to +8000 … −6000 kg after 20–50 s of good estimates, in steady
  // cruise (§5.3, Tests 4, 7, 8). Here: the textbook plant with ideal sensors, the true rolling
  // resistance 30 % above the nominal (truth.rolling_resistance_scale), a steady 50 km/h over 1 km
  // of flat road, 1.5 km of a −1.5 % grade and flat road again. On the flat φ = f_r·g = 0.13 m/s²
  // and the mismatch ΔF = 0.3·f_r·m·g = 150 N biases the local fit by ΔF/φ ≈ +30 %; downhill
  // φ = g·(f_r + sin θ) ≈ −0.02 m/s², where the forgetting RLS follows y/φ = m + ΔF/φ, far below
  // zero. Every estimate is explained by the error model (mass_error_model.hpp) with
  // e_k = the motor's losses + the rolling-resistance mismatch, both known. With P bounded by
  // kPMaxTorqueForm the same estimator moves by at most p_max·|φ·e| per update and stays physical.
  // The true rolling resistance is 1.3·C_r·(1 + v/160): the mismatch e = 0.3·C_r·(1 + v/160)·m·g·cos θ.
  test::TempDir dir;
  test::ShuttleDrive d;
  d.driveline = "rigid";
  d.truth = "rolling_resistance_scale = 1.3\n";
  d.road = "distance_m = [0, 1000, 1010, 2500, 2510]\ngrade_pct = [0, 0, -1.5, -1.5, 0]\n";
  d.cycle_csv = "t_s,speed_kmh\n0,0\n25,50\n300,50\n";
  d.estimators = "[[estimator]]\ntype = \"rls_ff\"\n\n[[estimator]]\ntype = \"rls_ff\"\nname = \"bounded\"\n"
                 "p_max_s4_per_m4 = " + std::to_string(kPMaxTorqueForm) +
                 "\n\n[[estimator]]\ntype = \"rls\"\n";
  d.score_after_s = 30.0;
  const std::vector<test::MassRecord> rec = test::run_recorded(test::shuttle_scenario(dir, d));
  const auto equation_error = [](const test::MassUpdate& u) {
    const double rolling = 0.3 * 0.01 * (1.0 + u.speed_mps * 3.6 / 160.0) * kTrueMassKg * kGravity;
    return test::motor_loss_error_n(u) + rolling;
  };
  const test::GainLaw laws[] = {{false, 0.995, kP0},
                                {false, 0.995, kP0, kPMaxTorqueForm * test::kShuttleTorqueFormScale},
                                {false, 1.0, kP0}};
  std::vector<double> predicted_min(3);
  for (std::size_t i = 0; i < 3; ++i) {
    const test::MassRecord& r = rec[i];
    CAPTURE(i);
    REQUIRE(r.updates.size() > 2000);
    std::vector<double> e;
    for (const test::MassUpdate& u : r.updates) e.push_back(equation_error(u));
    const test::Influence inf = test::influence(laws[i], r.updates);
    const std::vector<double> predicted = test::predicted_trajectory(inf, r.updates, 2000.0 - kTrueMassKg, e);
    // The model follows the estimate through the downhill's amplification: a residual r of the
    // model (quantisation, η between its points: a few N) moves m̂ by at most Σ K_k·|r| there; the
    // tolerance 5 % of m (200 kg) is that with r = 2 N over 1000 updates of K ≤ p·|φ| ≤ 0.1 kg/N.
    double worst = 0.0, pmin = 1e300;
    for (std::size_t k = 0; k < predicted.size(); ++k) {
      worst = std::max(worst, std::abs(r.updates[k].mass_kg - kTrueMassKg - predicted[k]));
      if (r.updates[k].t_s >= d.score_after_s) pmin = std::min(pmin, kTrueMassKg + predicted[k]);
    }
    predicted_min[i] = pmin;
    INFO("min " << r.min_mass_kg << " kg (predicted " << pmin << "), max " << r.max_mass_kg
                << " kg, worst distance to the model " << worst << " kg");
    CHECK(worst <= 0.05 * kTrueMassKg);
    WARN("C6 drive, estimator " << i << ": mass from " << r.min_mass_kg << " to " << r.max_mass_kg << " kg after 30 s (true "
         << kTrueMassKg << "), final " << r.final_mass_kg << " kg, worst distance to the error model " << worst << " kg");
  }
  // unbounded: below zero (the thesis's "unrealistic negative" masses); bounded and λ = 1: physical
  CHECK(rec[0].min_mass_kg < 0.0);
  CHECK(predicted_min[0] < 0.0);
  for (std::size_t i : {1, 2}) {
    CAPTURE(i);
    CHECK(rec[i].min_mass_kg > 0.5 * kTrueMassKg);
    CHECK(rec[i].max_mass_kg < 2.0 * kTrueMassKg);
  }
}

}  // namespace wb

namespace wb {

TEST_CASE("rls_ff: with the production sensors the error is the noise-free one plus what the preset's errors predict",
          "[rls_ff]") {
  // As rls's production test (rls_test.cpp), with the forgetting law: the prediction is the
  // exponentially weighted fit of the ideal run's data with the preset's errors
  // (mass_error_model.hpp, expected_final_mass), σ linearised; requirement |Δ − predicted| ≤ 4σ.
  // With λ = 0.995 only the last ~200 updates (20 s) count, so σ is larger than rls's.
  test::TempDir dir;
  test::ShuttleDrive d;
  d.cycle_csv = test::excitation_cycle(300.0);
  d.estimators = "[[estimator]]\ntype = \"rls_ff\"\n";
  const std::vector<test::MassRecord> ideal = test::run_recorded(test::shuttle_scenario(dir, d));
  d.sensors = "production";
  const std::vector<test::MassRecord> production = test::run_recorded(test::shuttle_scenario(dir, d));
  const test::GainLaw law{false, 0.995, kP0};
  const test::Influence inf = test::influence(law, ideal[0].updates);
  const test::ProductionPrediction p = test::production_prediction(law, inf, ideal[0].updates, kTrueMassKg, 2000.0, 4.0);
  const double delta = production[0].final_mass_kg - ideal[0].final_mass_kg;
  INFO("difference " << delta << " kg, predicted " << p.shift_kg << " kg, sigma " << p.sigma_kg << " kg");
  CHECK(std::abs(delta - p.shift_kg) <= 4.0 * p.sigma_kg);
  CHECK(p.sigma_kg < 0.03 * kTrueMassKg);
  WARN("rls_ff production: difference to ideal " << 100.0 * delta / kTrueMassKg << " %, predicted "
       << 100.0 * p.shift_kg / kTrueMassKg << " % ± " << 100.0 * p.sigma_kg / kTrueMassKg << " % (1 sigma)");
}

TEST_CASE("rls_ff: a regressor held near zero winds P up; the estimate stays finite", "[rls_ff]") {
  // Cruising at 50 km/h with the accelerometer reading −f_r·g: φ = f_r·g·(cos θ̂ − 1) = −1.1e-5 m/s²
  // on every update, so P grows by 1/λ per update (λ = 0.9, the smallest allowed) until P·φ² ≈ 1,
  // 8e9 s⁴/m² (an exact zero would overflow it, which MultiForgettingRls catches and repairs).
  MassRlsOptions o;
  o.lambda = 0.9;
  const NominalVehicle shuttle = nominal_vehicle(load_vehicle(test::library_dir() + "/vehicles/shuttle_ev.toml"));
  MassRls est("ff", shuttle, message_catalog("shuttle_ev").signals(), o);
  test::SyntheticShuttleBus bus;
  const double v = 50.0 / 3.6;
  const double f = -0.01 * (1.0 + 50.0 / 160.0) * kGravity;
  bus.run(est, 0.0, 800.0, [&](double) { return test::ShuttleSignals{v, 20.0, 0.0, f}; });
  CHECK(est.diagnostics().accepted_updates > 7000);
  CHECK(std::isfinite(est.estimate().mass_kg.value));
  CHECK(std::isfinite(est.diagnostics().p));
  CHECK(est.diagnostics().p > 1e8);  // wound up from 1.3
  // then excitation returns: finite, and the huge gain makes it jump to the data's y/φ at once
  bus.run(est, 800.0, 820.0, [&](double t) {
    return test::ShuttleSignals{v, 20.0 + 50.0 * std::sin(t), 0.0, f + 0.5 * std::sin(t)};
  });
  CHECK(std::isfinite(est.estimate().mass_kg.value));
}

}  // namespace wb
