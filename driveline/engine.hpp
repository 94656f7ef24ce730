#pragma once
/// @file
/// Quasi-static engine map: full-load torque and friction torque against speed.
///
/// @system Engine
/// inputs:  speed ω [rad/s], accelerator pedal p [0, 1]
/// output:  net brake torque T_net [N·m]
/// params:  EngineParams
/// T_net = p·(T_full(ω) + T_fric(ω)) − T_fric(ω)   (indicated torque p·(T_full + T_fric) scales with
/// fuelling; with the pedal up the engine motors against its friction: fuel cut-off)

#include <vector>

#include "core/linear_table.hpp"

namespace wb {

/// Largest engine torque J1939 reports, as a share of the reference torque (SPN 513/514: 125 %).
inline constexpr double kMaxReportedTorqueShare = 1.25;

/// Parameters of an engine map. SI units; tables are linear in speed between breakpoints.
struct EngineParams {
  std::vector<double> speed_radps;         ///< breakpoints of the maps [rad/s], increasing
  std::vector<double> full_load_torque_nm; ///< net torque at full load at each breakpoint [N·m], ≥ 0
  std::vector<double> friction_torque_nm;  ///< friction (motoring) torque at each breakpoint [N·m], ≥ 0
  double idle_speed_radps = 0.0;           ///< idle governor speed [rad/s]
  double launch_speed_radps = 0.0;         ///< speed held while the clutch slips at launch [rad/s], > idle
  double inertia_kgm2 = 0.0;               ///< crank, flywheel and clutch [kg·m²]
  double reference_torque_nm = 0.0;        ///< J1939 engine reference torque, SPN 544 [N·m]

  /// Throws InputError naming the first parameter that is NaN or outside its domain, or that the
  /// engine cannot mean: no full-load torque at idle or launch speed, or an indicated torque above
  /// 125 % of the reference torque (J1939 could not report it).
  void validate() const;
};

/// An engine map built once from its parameters.
class Engine {
 public:
  /// Validates and keeps the parameters.
  explicit Engine(EngineParams params);

  /// Net torque at full load at speed ω [N·m] (0 beyond the map's last breakpoint if it says so).
  double full_load_torque(double speed_radps) const { return full_load_(speed_radps); }
  /// Friction torque at speed ω [N·m], ≥ 0.
  double friction_torque(double speed_radps) const { return friction_(speed_radps); }
  /// Net brake torque at speed ω and pedal p [N·m].
  double net_torque(double speed_radps, double pedal) const;
  /// The parameters.
  const EngineParams& params() const { return params_; }

 private:
  EngineParams params_;
  LinearTable full_load_;
  LinearTable friction_;
};

}  // namespace wb
