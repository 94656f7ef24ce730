#pragma once
/// @file
/// Quasi-static diesel engine: full-load and friction torque against speed, an idle governor and a
/// lag of the torque behind the fuelling demand.
///
/// @system DieselEngine (a PrimeMover)
/// inputs:  speed ω [rad/s], demand d ∈ [0, 1] (the pedal, lagged by torque_lag_s in the plant)
/// output:  net shaft torque T_net [N·m]
/// params:  DieselEngineParams
/// T_net = d_f·(T_full(ω) + T_fric(ω)) − T_fric(ω),  d_f = max(d, d_gov(ω))
/// d_gov = clamp((ω_idle + Δω_gov − ω)/Δω_gov, 0, 1)     (proportional idle governor; none if Δω_gov = 0)
/// Indicated torque d_f·(T_full + T_fric) scales with fuelling; with the pedal up the engine motors
/// against its friction (fuel cut-off) until the governor holds it at idle.

#include <vector>

#include "core/linear_table.hpp"
#include "driveline/prime_mover.hpp"

namespace wb {

/// Largest engine torque J1939 reports, as a share of the reference torque (SPN 513/514: 125 %).
inline constexpr double kMaxReportedTorqueShare = 1.25;

/// Parameters of a diesel engine. SI units; tables are linear in speed between breakpoints.
struct DieselEngineParams {
  std::vector<double> speed_radps;         ///< breakpoints of the maps [rad/s], increasing
  std::vector<double> full_load_torque_nm; ///< net torque at full load at each breakpoint [N·m], ≥ 0
  std::vector<double> friction_torque_nm;  ///< friction (motoring) torque at each breakpoint [N·m], ≥ 0
  double idle_speed_radps = 0.0;           ///< idle governor speed [rad/s]
  double governor_band_radps = 0.0;        ///< Δω_gov: the governor fuels fully at idle, not at idle + band [rad/s]
  double torque_lag_s = 0.0;               ///< first-order lag of the torque behind the pedal [s]
  double inertia_kgm2 = 0.0;               ///< crank, flywheel and clutch [kg·m²]
  double reference_torque_nm = 0.0;        ///< J1939 engine reference torque, SPN 544 [N·m]

  /// Throws InputError naming the first parameter that is NaN or outside its domain, or that the
  /// engine cannot mean: no full-load torque at idle, or an indicated torque above 125 % of the
  /// reference torque (J1939 could not report it).
  void validate() const;
};

/// A diesel engine built once from its parameters.
class DieselEngine final : public PrimeMover {
 public:
  /// Validates and keeps the parameters.
  explicit DieselEngine(DieselEngineParams params);

  double shaft_torque_nm(double speed_radps, double demand) const override;
  /// The friction torque: J1939 SPN 513 is indicated torque, net plus friction.
  double internal_loss_torque_nm(double speed_radps, double shaft_torque_nm) const override;
  double regen_capacity_nm(double) const override { return 0.0; }
  double inertia_kgm2() const override { return params_.inertia_kgm2; }
  double idle_speed_radps() const override { return params_.idle_speed_radps; }
  double torque_lag_s() const override { return params_.torque_lag_s; }

  /// Net torque at full load at speed ω [N·m] (0 beyond the map's last breakpoint if it says so).
  double full_load_torque(double speed_radps) const { return full_load_(speed_radps); }
  /// Friction torque at speed ω [N·m], ≥ 0.
  double friction_torque(double speed_radps) const { return friction_(speed_radps); }
  /// The parameters.
  const DieselEngineParams& params() const { return params_; }

 private:
  DieselEngineParams params_;
  LinearTable full_load_;
  LinearTable friction_;
};

}  // namespace wb
