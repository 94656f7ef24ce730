#pragma once
/// @file
/// gd: the vehicle mass by gradient descent on the torque error ([Shuttle 2024] eq. 3.8), on the
/// kinematic grade measured from the accelerometer (eq. 3.3).
///
/// @system MassGradientDescent
///   inputs   the decoded bus (via KinematicGradeRegression): wheel speed, motor torque (or the
///            J1939 percent torques), brake switch, longitudinal acceleration (specific force)
///   outputs  Estimate: mass [kg], grade [rad] (the kinematic grade, positive uphill)
///   state    m̂ [kg], the regression's filters and gate
///   parameters  MassGradientDescentOptions; NominalVehicle (C_r, C_dA, ρ, r_w, ratio, efficiency, inertias)
///
/// Law (eq. 3.8, ṁ = p_0·φ_T·T̃ with T̃ = T_meas − T̂ the torque error, eq. 3.7), discretised at
/// the accelerometer's period Δt and in the force form (see kinematic_grade_regression.hpp):
///   m̂ ← m̂ + Δt·γ·φ·(y − φ·m̂),   γ = p_0·c²,  c = r_w/(G·η)
/// with the errata of eq. 3.5/3.6 followed as there. The thesis gives no p_0; the default 1000
/// s³/m⁴ (γ = 1.32 s³/m² on the shuttle) gives a time constant 1/(γ·φ²) of 45 s when cruising on
/// the flat at 50 km/h (φ = f_r·g = 0.13 m/s²) and of 3 s at 0.5 m/s², and keeps the recursion
/// stable (Δt·γ·φ² < 2) up to |φ| = 3.9 m/s² at 10 Hz, twice the shuttle's launch acceleration.
/// Above that bound the plain law diverges, as printed; an update whose result is not finite is
/// not taken (counted) so the estimate stays finite.
///
/// Validity: as rls (mass_rls.hpp): after min_updates accepted updates, while m̂ lies in
/// [0.5·unladen, 2·max]. No variance.

#include <cstdint>
#include <string>

#include "estimators/estimator.hpp"
#include "estimators/kinematic_grade_regression.hpp"
#include "estimators/nominal_vehicle.hpp"

namespace wb {

/// Options of gd, SI; the gain in the thesis's torque form (see file comment).
struct MassGradientDescentOptions {
  double gain = 1000.0;             ///< p_0 of eq. 3.8, torque form [s³/m⁴] (not in the thesis: derived, file comment)
  double initial_mass_kg = 2000.0;  ///< m̂(0) [kg] ([Shuttle 2024] §4, Fig. 4.3)
  std::uint32_t min_updates = 50;   ///< accepted updates before the mass is valid (5 s at 10 Hz) [-]
  KinematicGradeRegression::Options regression;  ///< filters, gate, rolling-resistance model
  /// Throws InputError naming the first invalid option.
  void validate() const;
};

/// What gd has done so far.
struct MassGradientDescentDiagnostics {
  std::uint64_t samples = 0;           ///< paired samples produced
  std::uint64_t accepted_updates = 0;  ///< samples that passed the gate and updated m̂
  std::uint64_t overflows = 0;         ///< updates not taken because their result was not finite
  double last_update_t_s = -1.0;       ///< time of the last accepted update [s]
  double regressor_mps2 = 0.0;         ///< φ of the last accepted update [m/s²]
  double output_n = 0.0;               ///< y of the last accepted update [N]
  double error_n = 0.0;                ///< a-priori error y − φ·m̂ of the last update [N]
};

/// Mass by gradient descent on the kinematic grade (see file comment).
class MassGradientDescent final : public Estimator {
 public:
  /// An estimator called `name` for `vehicle` (validated), reading a bus that carries `signals`.
  MassGradientDescent(std::string name, const NominalVehicle& vehicle, const SignalSet& signals,
                      const MassGradientDescentOptions& options);

  /// Reads the bus at tick t_s; updates m̂ when an accepted paired sample arrived.
  void update(double t_s, const SignalSnapshot& signals) override;
  /// Current mass and kinematic grade.
  Estimate estimate() const override { return estimate_; }
  /// Instance name.
  const std::string& name() const override { return name_; }
  /// Counters and the last update's internals.
  const MassGradientDescentDiagnostics& diagnostics() const { return diagnostics_; }
  /// The last paired sample (φ, y, grade, gate).
  const KinematicSample& sample() const { return regression_.sample(); }
  /// The options it was built with.
  const MassGradientDescentOptions& options() const { return options_; }
  /// γ = p_0·c², the force-form gain [s³/m²].
  double force_gain() const { return force_gain_; }

 private:
  void refresh_mass();

  std::string name_;
  MassGradientDescentOptions options_;
  double force_gain_;
  double band_min_kg_;
  double band_max_kg_;
  KinematicGradeRegression regression_;
  double mass_kg_;
  Estimate estimate_;
  MassGradientDescentDiagnostics diagnostics_;
};

}  // namespace wb
