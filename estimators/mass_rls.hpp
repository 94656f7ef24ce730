#pragma once
/// @file
/// rls and rls_ff: the vehicle mass by recursive least squares, without forgetting (rls, [Shuttle
/// 2024] eq. 3.9–3.11) or with one forgetting factor (rls_ff, eq. 3.12–3.13, λ = 0.995), on the
/// kinematic grade measured from the accelerometer (eq. 3.3). One class, two registry types that
/// differ only in the default of `lambda`.
///
/// @system MassRls
///   inputs   the decoded bus (via KinematicGradeRegression): wheel speed, motor torque (or the
///            J1939 percent torques), brake switch, longitudinal acceleration (specific force)
///   outputs  Estimate: mass [kg], grade [rad] (the kinematic grade, positive uphill)
///   state    θ = m̂ [kg], P [s⁴/m², force form], the regression's filters and gate
///   parameters  MassRlsOptions; NominalVehicle (C_r, C_dA, ρ, r_w, ratio, efficiency, inertias)
///
/// Regression (one per accelerometer frame, 10 Hz on the shuttle; see kinematic_grade_regression.hpp):
///   y = F_t − F_aero − m_rot·a [N] = m·φ,   φ = f + f_r(v)·g·cos θ̂ [m/s²]
/// Algorithm: MultiForgettingRls<1>, per accepted sample
///   P ← P/λ;   k = P·φ/(1 + P·φ²);   m̂ ← m̂ + k·(y − φ·m̂);   P ← P − k·φ·P
/// i.e. eq. 3.9–3.11 for λ = 1 and the textbook exponential forgetting P ← P/(λ + φ²·P) for λ < 1.
/// Erratum followed: eq. 3.13 as printed, P ← P − k·φ·P/λ with eq. 3.9's gain, is not the
/// forgetting RLS (it turns P negative once P·φ² > λ/(1 − λ), the extraction's §3.4 H1); the
/// standard form is used. The thesis's P(0) = 1000 and the bounds are given in its torque form
/// (regressor c·φ, c = r_w/(G·η)) and multiplied by c² here (1.32 s⁴/m² on the shuttle).
///
/// Covariance bounds (anti-windup), off by default as in the thesis: with λ < 1 and φ ≈ 0 (cruise
/// downhill, where f ≈ −f_r·g) P grows as λ^−n and the next model error is amplified into
/// unphysical masses ([Shuttle 2024] §5: +8000 … −6000 kg, claim C6; the extraction's §3.4 H2).
/// p_max (and p_min) clamp P; each update is a convex step m̂ ← (1 − α)·m̂ + α·y/φ with
/// α = P·φ²/(1 + P·φ²), so with P ≤ p_max a sample moves m̂ by at most p_max·|φ·(y − φ·m̂)|.
/// A rule for the bound: p_max = (1 − λ)/φ_min², P no wider than a steady regressor φ_min keeps
/// it (φ_min = 0.2 m/s², λ = 0.995: 0.125 s⁴/m², 95 in the torque form); a bound below P(0) starts
/// P at the bound.
///
/// Validity: valid after min_updates accepted updates while m̂ lies in the plausible band
/// [0.5·unladen, 2·max] of the nominal vehicle; outside it the value is still reported (what the
/// thesis's estimator computes) but not valid. No projection: the thesis has none. P is the
/// covariance only up to the unknown equation-error variance: no variance is reported. An update that
/// would take m̂ past the double range (absurd but finite data) restarts from the m̂ before it with
/// P(0), counted in `overflows`, so the estimate stays finite.

#include <cstdint>
#include <string>

#include "estimators/estimator.hpp"
#include "estimators/kinematic_grade_regression.hpp"
#include "estimators/multi_forgetting_rls.hpp"
#include "estimators/nominal_vehicle.hpp"

namespace wb {

/// Options of rls and rls_ff, SI; gains in the thesis's torque form (see file comment).
struct MassRlsOptions {
  double lambda = 1.0;             ///< forgetting factor per update, [0.9, 1] (rls 1, rls_ff 0.995: §3.4)
  double initial_mass_kg = 2000.0; ///< m̂(0) [kg] ([Shuttle 2024] §4, Fig. 4.3)
  double p0 = 1000.0;              ///< P(0), torque form [s⁴/m⁴] (eq. 3.11: "P(0) = 1000")
  double p_min = 0.0;              ///< lower bound of P, torque form [s⁴/m⁴]; 0: none
  double p_max = 0.0;              ///< upper bound of P (anti-windup), torque form [s⁴/m⁴]; 0: none (the thesis); below p0 P starts at it
  std::uint32_t min_updates = 50;  ///< accepted updates before the mass is valid (5 s at 10 Hz) [-]
  KinematicGradeRegression::Options regression;  ///< filters, gate, rolling-resistance model
  /// Throws InputError naming the first invalid option.
  void validate() const;
};

/// What rls / rls_ff has done so far, for traces, tests and studies.
struct MassRlsDiagnostics {
  std::uint64_t samples = 0;           ///< paired samples produced
  std::uint64_t accepted_updates = 0;  ///< samples that passed the gate and updated m̂
  std::uint64_t p_clamps = 0;          ///< updates that clamped P to [p_min, p_max]
  std::uint64_t p_losses = 0;          ///< updates that found P not positive (repaired)
  std::uint64_t overflows = 0;         ///< updates whose m̂ left the double range: restarted from m̂ before it, P(0)
  double last_update_t_s = -1.0;       ///< time of the last accepted update [s]
  double regressor_mps2 = 0.0;         ///< φ of the last accepted update [m/s²]
  double output_n = 0.0;               ///< y of the last accepted update [N]
  double error_n = 0.0;                ///< a-priori error y − φ·m̂ of the last update [N]
  double p = 0.0;                      ///< current P, force form [s⁴/m²]
};

/// Mass by RLS with an optional forgetting factor on the kinematic grade (see file comment).
class MassRls final : public Estimator {
 public:
  /// An estimator called `name` for `vehicle` (validated), reading a bus that carries `signals`.
  MassRls(std::string name, const NominalVehicle& vehicle, const SignalSet& signals, const MassRlsOptions& options);

  /// Reads the bus at tick t_s; updates m̂ when an accepted paired sample arrived.
  void update(double t_s, const SignalSnapshot& signals) override;
  /// Current mass and kinematic grade.
  Estimate estimate() const override { return estimate_; }
  /// Instance name.
  const std::string& name() const override { return name_; }
  /// Counters and the last update's internals.
  const MassRlsDiagnostics& diagnostics() const { return diagnostics_; }
  /// The last paired sample (φ, y, grade, gate).
  const KinematicSample& sample() const { return regression_.sample(); }
  /// The options it was built with.
  const MassRlsOptions& options() const { return options_; }

 private:
  using Rls = MultiForgettingRls<1>;
  static Rls::Options rls_options(const NominalVehicle& vehicle, const MassRlsOptions& options);
  void refresh_mass();

  std::string name_;
  MassRlsOptions options_;
  double band_min_kg_;
  double band_max_kg_;
  KinematicGradeRegression regression_;
  Rls rls_;
  Estimate estimate_;
  MassRlsDiagnostics diagnostics_;
};

}  // namespace wb
