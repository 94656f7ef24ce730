#pragma once
/// @file
/// The fast longitudinal plant: a point-mass vehicle on a graded road driven through the driveline,
/// integrated by fixed-step RK4 (plant/rk4_integrator.hpp). The Monte-Carlo workhorse.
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

#include "driveline/driveline.hpp"
#include "plant/plant.hpp"
#include "plant/rk4_integrator.hpp"
#include "plant/vehicle_params.hpp"
#include "road_profiles/road.hpp"

namespace wb {

/// Integration settings of the plant.
struct PlantOptions {
  double max_step_s = 0.01;  ///< longest RK4 step [s], in (0, 0.01]: one step per 10 ms tick
};

/// Longitudinal plant of a wheeled vehicle with a stepped gearbox.
class LongitudinalPlant final : public Plant, private OdeSystem {
 public:
  /// Builds the plant at rest at distance 0, in neutral with the clutch open. `road` must outlive it.
  LongitudinalPlant(const VehicleParams& params, const Road& road, const PlantOptions& options = {});
  // The integrator holds a reference to the plant: it must stay where it was built.
  LongitudinalPlant(const LongitudinalPlant&) = delete;
  LongitudinalPlant& operator=(const LongitudinalPlant&) = delete;
  LongitudinalPlant(LongitudinalPlant&&) = delete;
  LongitudinalPlant& operator=(LongitudinalPlant&&) = delete;

  /// Restarts at time t, distance s and speed v (no history kept).
  void reset(double t_s, double distance_m, double speed_mps);
  /// Advances to t_end with `controls` held (the controls apply from the current time).
  /// Throws RunFailure if the state stops being finite.
  void advance(const Controls& controls, double t_end_s) override;
  /// The truth at the current time.
  TruthSample truth() const override;
  /// What the driveline could push with now, for a driver's feed-forward.
  WheelForceRange wheel_force_range() const override;
  /// True while a gear change interrupts the torque.
  bool shifting() const override { return driveline_.gearbox().shifting(); }
  /// RK4 steps and right-hand sides, located events (standstill, clutch lock and slip).
  PlantStats stats() const override { return {integrator_.steps(), integrator_.rhs_evaluations(), events_}; }
  /// Current time [s].
  double time() const { return t_; }
  /// Clutch state now.
  ClutchState clutch_state() const { return clutch_; }
  /// The true parameters.
  const VehicleParams& params() const { return params_; }

 private:
  // OdeSystem, for the integrator.
  /// Two states: distance [m], speed [m/s].
  std::size_t state_count() const override { return 2; }
  /// ẏ = f(y) with the current discrete state and controls.
  void calc_derivatives(double t, const double* y, double* ydot) const override;
  /// Three roots: standstill, clutch lock, clutch slip.
  std::size_t root_count() const override;
  /// Root functions: standstill, clutch lock, clutch slip.
  void calc_roots(double t, const double* y, double* g) const override;

  struct Forces;
  Forces calc_forces(double distance_m, double speed_mps) const;
  ClutchState select_clutch_state(double speed_mps) const;
  bool stays_at_rest() const;

  VehicleParams params_;
  const Road& road_;
  Driveline driveline_;
  PlantOptions options_;
  Rk4Integrator integrator_;
  Controls controls_;
  ClutchState clutch_ = ClutchState::kOpen;
  long events_ = 0;
  bool at_rest_ = true;
  double t_ = 0.0;
  double y_[2] = {0.0, 0.0};  // distance [m], speed [m/s]
};

}  // namespace wb
