#pragma once
/// @file
/// The fast longitudinal plant: a point-mass vehicle on a graded road driven through the driveline,
/// integrated by CVODE. The Monte-Carlo workhorse.
///
/// @system LongitudinalPlant
/// inputs:  Controls (pedal, brake demand, clutch, gear request), held over a tick
/// outputs: TruthSample
/// states:  distance s [m], speed v [m/s]; discrete: gearbox gear and shift, clutch state, standstill
/// params:  VehicleParams, Road
/// (m + (J_w + J_d)/r²)·v̇ = T_w/r − C_r·m·g·cos θ(s) − ½ρ·C_dA·v² − m·g·sin θ(s) − b·F_brake,max
///                                                            ([RTME 2023] eq. 2-11; J_d, T_w from Driveline)
/// The vehicle does not roll backwards: at standstill, rolling resistance and brake hold it until
/// the driving force beats them.

#include <memory>

#include "core/controls.hpp"
#include "core/truth_sample.hpp"
#include "driveline/driveline.hpp"
#include "plant/cvode_integrator.hpp"
#include "plant/vehicle_params.hpp"
#include "road_profiles/road.hpp"

namespace wb {

/// Wheel force the driveline could give now with the pedal up and fully down [N].
struct WheelForceRange {
  double pedal_up_n = 0.0;    ///< at pedal 0 (engine braking in gear, 0 when open)
  double pedal_down_n = 0.0;  ///< at pedal 1
};

/// Integration settings of the plant.
struct PlantOptions {
  double relative_tolerance = 1e-7;      ///< CVODE relative tolerance [-]
  double distance_tolerance_m = 1e-5;    ///< absolute tolerance of distance [m]
  double speed_tolerance_mps = 1e-7;     ///< absolute tolerance of speed [m/s]
};

/// Longitudinal plant of a wheeled vehicle with a stepped gearbox.
class LongitudinalPlant {
 public:
  /// Builds the plant at rest at distance 0, in neutral with the clutch open. `road` must outlive it.
  LongitudinalPlant(const VehicleParams& params, const Road& road, const PlantOptions& options = {});
  // CVODE holds `this` as its user data: the plant must stay where it was built.
  LongitudinalPlant(const LongitudinalPlant&) = delete;
  LongitudinalPlant& operator=(const LongitudinalPlant&) = delete;
  LongitudinalPlant(LongitudinalPlant&&) = delete;
  LongitudinalPlant& operator=(LongitudinalPlant&&) = delete;

  /// Restarts at time t, distance s and speed v (no history kept).
  void reset(double t_s, double distance_m, double speed_mps);
  /// Advances to t_end with `controls` held (the controls apply from the current time).
  /// Throws RunFailure if the integrator fails or the state stops being finite.
  void advance(const Controls& controls, double t_end_s);
  /// The truth at the current time.
  TruthSample truth() const;
  /// What the driveline could push with now, for a driver's feed-forward.
  WheelForceRange wheel_force_range() const;
  /// Current time [s].
  double time() const { return t_; }
  /// True while a gear change interrupts the torque.
  bool shifting() const { return driveline_.gearbox().shifting(); }
  /// Clutch state now.
  ClutchState clutch_state() const { return clutch_; }
  /// Internal CVODE steps so far (for benchmarks).
  long integrator_steps() const { return integrator_->steps(); }
  /// CVODE re-initialisations so far: one per jump of the right-hand side (for benchmarks).
  long integrator_reinits() const { return integrator_->reinits(); }
  /// The true parameters.
  const VehicleParams& params() const { return params_; }

  // CVODE callbacks (public so the C adapters can reach them; not part of the model's interface).
  /// ẏ = f(y) with the current discrete state and controls.
  int calc_derivatives(const double* y, double* ydot) const;
  /// Root functions: standstill, clutch lock, clutch slip.
  int calc_roots(const double* y, double* g) const;

 private:
  struct Forces;
  Forces calc_forces(double distance_m, double speed_mps) const;
  ClutchState select_clutch_state(double speed_mps) const;
  bool stays_at_rest() const;
  void restart_integrator();

  VehicleParams params_;
  const Road& road_;
  Driveline driveline_;
  std::unique_ptr<CvodeIntegrator> integrator_;
  Controls controls_;
  ClutchState clutch_ = ClutchState::kOpen;
  int integrated_gear_ = 0;  // the gear the integrator's history was built with
  bool at_rest_ = true;
  double t_ = 0.0;
  double y_[2] = {0.0, 0.0};  // distance [m], speed [m/s]
};

}  // namespace wb
