#pragma once
/// @file
/// rls_mff: mass and road grade by recursive least squares with multiple forgetting factors,
/// decoupled form of Vahidi, Stefanopoulou & Peng 2005 (seed 001 §3.5, tuning §3.7).
///
/// @system RlsMff
///   inputs   the decoded bus (via LongitudinalRegression): wheel speed, engine and friction torque,
///            gear, brake and clutch switches
///   outputs  Estimate: mass [kg], grade [rad] (positive uphill), valid
///   state    θ = [θ1, θ2] = [1/m [1/kg], C_r·cos θ + sin θ [-]] (indices MassGradeState::kInvMass,
///            kGradeTerm), P = [P1 [1/N²], P2 [s⁴/m²]], the regression model's filters and gate
///   parameters  RlsMffOptions; NominalVehicle (nominal C_r, C_dA, ρ, driveline, inertias)
///
/// Regression (one per accepted CCVS1 wheel-speed frame, 10 Hz on J1939):
///   y  = a                                 filtered wheel acceleration [m/s²]
///   φ1 = F_t − F_aero − m_rot·â            filtered force [N];  θ1 = 1/m
///   φ2 = −g                                [m/s²];              θ2 = C_r·cos θ + sin θ
///   from (m + m_rot)·a = F_t − F_aero − m·g·(C_r·cos θ + sin θ)  ⇔  a = θ1·(F_t − F_aero − m_rot·a) + φ2·θ2.
/// â in the inertia term is the model's a-priori acceleration â = (θ̂1·F − g·θ̂2)/(1 + θ̂1·m_rot)
/// (F = filtered F_t − F_aero), i.e. φ1 = (F + m_rot·g·θ̂2)/(1 + θ̂1·m_rot). At the true θ it equals
/// F − m_rot·a exactly; using the measured a there instead would put the speed noise on both sides
/// of the regression (correlated errors in variables), a mass bias of about m·m_rot·σ_a²/var(φ1):
/// +0.16 % for the default bus noise in the tests' 4th-gear run (paired 24-seed ensemble; the
/// a-priori form's mean error there is −0.08 % ± 0.06 %, i.e. no bias to that resolution).
///
/// Algorithm: MultiForgettingRls<2> with λ = [lambda_mass, lambda_grade] per update, P clamped to
/// [p_min, p_max] (anti wind-up, see multi_forgetting_rls.hpp), θ1 projected onto
/// [1/(2·max_mass), 1/(0.5·unladen_mass)] so the mass stays in the plausible band
/// [0.5·unladen, 2·max] (seed 001 reports unprojected RLS diverging to negative masses), θ2 onto
/// [−0.5, 0.5] (±29°).
/// Grade: θ2 = √(1 + C_r²)·sin(θ + atan C_r)  ⇒  θ = asin(θ2/√(1 + C_r²)) − atan(C_r), nominal C_r.
/// Mass: 1/θ̂1; a θ̂1 ≤ 0 (impossible with the projection, kept as a guard) keeps the last good mass.
///
/// Validity: valid once min_excited_updates accepted updates were "excited", i.e. had
/// |φ1 − φ̄1|·θ̂1 ≥ min_excitation_mps2, where φ̄1 is φ1 averaged with the grade forgetting factor
/// (the part of φ1 the fast grade term cannot absorb, so the part that carries mass information),
/// and while the last update did not have to project θ1 onto the mass band.
///
/// Known property (not a bug, worth studying in the harness): θ1 is corrected from the same error as
/// the fast θ2, which absorbs the slow part of it, but P1 shrinks with all of φ1², DC included. On a
/// steady drive where φ1 ≈ m·g·θ2 + small variation, the mass converges like n^−r with
/// r ≈ var(φ1)/E[φ1²] before forgetting takes over, i.e. slowly on grades with little excitation.

#include <cstdint>
#include <string>

#include "estimators/estimator.hpp"
#include "estimators/longitudinal_regression.hpp"
#include "estimators/multi_forgetting_rls.hpp"
#include "estimators/nominal_vehicle.hpp"

namespace wb {

/// Named indices of the rls_mff parameter vector.
struct MassGradeState {
  static constexpr int kInvMass = 0;    ///< θ1 = 1/m [1/kg]
  static constexpr int kGradeTerm = 1;  ///< θ2 = C_r·cos θ + sin θ [-]
  static constexpr int kSize = 2;       ///< number of parameters
};

/// Options of rls_mff, SI (the registry converts km/h and degrees).
struct RlsMffOptions {
  double lambda_mass = 0.999;        ///< forgetting factor of θ1 per update, (0, 1] (seed 001 §3.7)
  double lambda_grade = 0.95;        ///< forgetting factor of θ2 per update, (0, 1] (seed 001 §3.7)
  double initial_mass_kg = 0.0;      ///< start mass [kg]; 0: midway between unladen and max mass
  double initial_grade_rad = 0.0;    ///< start grade [rad]
  double p0_inv_mass = 1e-8;         ///< initial P1 [1/N²]
  double p0_grade_term = 0.05;       ///< initial P2 [s⁴/m²]
  double p_min_inv_mass = 1e-14;     ///< lower clamp of P1 [1/N²]
  double p_max_inv_mass = 1e-8;      ///< upper clamp of P1 [1/N²]
  double p_min_grade_term = 1e-6;    ///< lower clamp of P2 [s⁴/m²]
  double p_max_grade_term = 0.05;    ///< upper clamp of P2 [s⁴/m²]
  LongitudinalRegression::Options regression;  ///< pre-filter cut-off, speed period, gate
  double min_excitation_mps2 = 0.05; ///< an update counts as excited above this |φ1 − φ̄1|/m̂ [m/s²]
  std::uint32_t min_excited_updates = 100;  ///< excited updates before the estimate is valid [-]
  /// Throws InternalError naming the first invalid option.
  void validate() const;
};

/// What rls_mff has done so far, for traces, tests and studies.
struct RlsMffDiagnostics {
  std::uint64_t samples = 0;            ///< filtered regression samples (one per clean speed interval)
  std::uint64_t accepted_updates = 0;   ///< samples that passed the gate and updated θ
  std::uint64_t excited_updates = 0;    ///< accepted updates that were excited
  std::uint64_t mass_projections = 0;   ///< updates that projected θ1 onto the mass band
  std::uint64_t p_clamps_inv_mass = 0;  ///< updates that clamped P1
  std::uint64_t p_clamps_grade_term = 0;  ///< updates that clamped P2
  double last_update_t_s = -1.0;        ///< time of the last accepted update [s]
  double phi_inv_mass = 0.0;            ///< φ1 of the last accepted update [N]
  double accel_mps2 = 0.0;              ///< y of the last accepted update [m/s²]
  double error_mps2 = 0.0;              ///< a-priori prediction error e of the last update [m/s²]
  double p_inv_mass = 0.0;              ///< current P1 [1/N²]
  double p_grade_term = 0.0;            ///< current P2 [s⁴/m²]
  double inv_mass = 0.0;                ///< current θ̂1 [1/kg]
  double grade_term = 0.0;              ///< current θ̂2 [-]
};

/// Mass and grade by decoupled multiple-forgetting RLS (see file comment).
class RlsMff final : public Estimator {
 public:
  /// An estimator called `name` for `vehicle` (validated) with `options` (validated).
  RlsMff(std::string name, const NominalVehicle& vehicle, const RlsMffOptions& options);

  /// Reads the bus at tick t_s; updates θ when a new, accepted wheel-speed sample arrived.
  void update(double t_s, const SignalSnapshot& signals) override;
  /// Current mass and grade.
  Estimate estimate() const override { return estimate_; }
  /// Instance name.
  const std::string& name() const override { return name_; }
  /// Counters and the last update's internals.
  const RlsMffDiagnostics& diagnostics() const { return diagnostics_; }
  /// The options it was built with (initial mass resolved).
  const RlsMffOptions& options() const { return options_; }

 private:
  using Rls = MultiForgettingRls<MassGradeState::kSize>;
  static Rls::Options rls_options(const NominalVehicle& vehicle, const RlsMffOptions& options);
  void refresh_estimate(bool projected);

  std::string name_;
  RlsMffOptions options_;
  double rolling_resistance_;
  double grade_norm_;        // √(1 + C_r²)
  double grade_offset_rad_;  // atan(C_r)
  LongitudinalRegression regression_;
  Rls rls_;
  double phi_mean_ = 0.0;
  bool have_phi_mean_ = false;
  double last_good_mass_kg_;
  Estimate estimate_;
  RlsMffDiagnostics diagnostics_;
};

}  // namespace wb
