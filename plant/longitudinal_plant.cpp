#include "plant/longitudinal_plant.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/units.hpp"

namespace wb {
namespace {

// Root indices.
constexpr int kRootStandstill = 0;  // v falls to 0
constexpr int kRootClutchLock = 1;  // a slipping clutch reaches launch speed and locks
constexpr int kRootClutchSlip = 2;  // a locked clutch would drag the engine below idle
// Relative margin so a state reached exactly at a root is taken as past it.
constexpr double kRootMargin = 1e-6;
// A span shorter than this (a shift ending a hair before the tick) is stepped over [s].
constexpr double kNegligibleSpan_s = 1e-9;

int plant_rhs(double /*t*/, const double* y, double* ydot, void* user) {
  return static_cast<const LongitudinalPlant*>(user)->calc_derivatives(y, ydot);
}

int plant_roots(double /*t*/, const double* y, double* g, void* user) {
  return static_cast<const LongitudinalPlant*>(user)->calc_roots(y, g);
}

}  // namespace

struct LongitudinalPlant::Forces {
  DrivelineOutput driveline;
  double grade_rad = 0.0;
  double traction_n = 0.0;
  double rolling_n = 0.0;
  double aero_n = 0.0;
  double grade_n = 0.0;
  double brake_n = 0.0;
  double effective_mass_kg = 0.0;

  double accel() const {
    return (traction_n - rolling_n - aero_n - grade_n - brake_n) / effective_mass_kg;
  }
};

LongitudinalPlant::LongitudinalPlant(const VehicleParams& params, const Road& road, const PlantOptions& options)
    : params_((params.validate(), params)), road_(road), driveline_(params_.driveline) {
  CvodeTolerances tolerances;
  tolerances.relative = options.relative_tolerance;
  tolerances.absolute = {options.distance_tolerance_m, options.speed_tolerance_mps};
  integrator_ = std::make_unique<CvodeIntegrator>(2, plant_rhs, plant_roots, std::vector<int>{-1, +1, -1},
                                                  tolerances, this);
  reset(0.0, 0.0, 0.0);
}

void LongitudinalPlant::reset(double t_s, double distance_m, double speed_mps) {
  t_ = t_s;
  y_[0] = distance_m;
  y_[1] = speed_mps;
  at_rest_ = speed_mps <= 0.0;
  clutch_ = select_clutch_state(speed_mps);
  integrated_gear_ = driveline_.gearbox().engaged();
  restart_integrator();
}

void LongitudinalPlant::restart_integrator() { integrator_->reinit(t_, y_); }

LongitudinalPlant::Forces LongitudinalPlant::calc_forces(double distance_m, double speed_mps) const {
  const BodyParams& body = params_.body;
  Forces f;
  f.driveline = driveline_.evaluate(clutch_, driveline_.gearbox().engaged(), speed_mps / body.wheel_radius_m,
                                    controls_.accelerator_pedal);
  f.grade_rad = road_.grade_rad(distance_m);
  const double weight = body.mass_kg * kGravity;
  f.traction_n = f.driveline.wheel_torque_nm / body.wheel_radius_m;
  f.rolling_n = body.rolling_resistance_coeff * weight * std::cos(f.grade_rad);
  f.aero_n = 0.5 * body.air_density_kgpm3 * body.drag_area_m2 * speed_mps * std::abs(speed_mps);
  f.grade_n = weight * std::sin(f.grade_rad);
  f.brake_n = controls_.brake_demand * body.max_brake_force_n;
  f.effective_mass_kg = body.mass_kg + (body.wheel_inertia_kgm2 + f.driveline.reflected_inertia_kgm2) /
                                           (body.wheel_radius_m * body.wheel_radius_m);
  return f;
}

int LongitudinalPlant::calc_derivatives(const double* y, double* ydot) const {
  ydot[0] = y[1];
  ydot[1] = calc_forces(y[0], y[1]).accel();
  return std::isfinite(ydot[1]) ? 0 : 1;
}

int LongitudinalPlant::calc_roots(const double* y, double* g) const {
  const int gear = driveline_.gearbox().engaged();
  const double engine_speed = gear > 0 ? y[1] / params_.body.wheel_radius_m * driveline_.overall_ratio(gear) : 0.0;
  const EngineParams& engine = params_.driveline.engine;
  g[kRootStandstill] = y[1];
  g[kRootClutchLock] = clutch_ == ClutchState::kSlipping ? engine_speed - engine.launch_speed_radps : 1.0;
  g[kRootClutchSlip] = clutch_ == ClutchState::kLocked ? engine_speed - engine.idle_speed_radps : 1.0;
  return 0;
}

ClutchState LongitudinalPlant::select_clutch_state(double speed_mps) const {
  const int gear = driveline_.gearbox().engaged();
  if (controls_.clutch_depressed || gear == 0) return ClutchState::kOpen;
  const double engine_speed = speed_mps / params_.body.wheel_radius_m * driveline_.overall_ratio(gear);
  const EngineParams& engine = params_.driveline.engine;
  const double threshold = clutch_ == ClutchState::kLocked ? engine.idle_speed_radps : engine.launch_speed_radps;
  return engine_speed >= threshold * (1.0 - kRootMargin) ? ClutchState::kLocked : ClutchState::kSlipping;
}

bool LongitudinalPlant::stays_at_rest() const {
  const Forces f = calc_forces(y_[0], 0.0);
  return f.traction_n - f.grade_n <= f.rolling_n + f.brake_n;
}

void LongitudinalPlant::advance(const Controls& controls, double t_end_s) {
  Gearbox& gearbox = driveline_.gearbox();
  const bool clutch_pedal_changed = controls.clutch_depressed != controls_.clutch_depressed;
  controls_ = controls;
  gearbox.request(controls.gear_request, t_);
  bool restart = clutch_pedal_changed;
  while (t_ < t_end_s) {
    gearbox.update(t_);
    const ClutchState clutch = select_clutch_state(y_[1]);
    if (clutch != clutch_ || gearbox.engaged() != integrated_gear_) restart = true;  // the RHS jumps
    clutch_ = clutch;
    integrated_gear_ = gearbox.engaged();
    const double t_stop = gearbox.shifting() ? std::min(t_end_s, gearbox.shift_end_s()) : t_end_s;
    if (at_rest_) {
      if (stays_at_rest()) {
        t_ = t_stop;
        continue;
      }
      at_rest_ = false;
      restart = true;
    }
    if (t_stop - t_ <= kNegligibleSpan_s) {  // CVODE cannot start a step this short; nothing moves in it
      t_ = t_stop;
      restart = true;
      continue;
    }
    if (restart) restart_integrator();
    restart = false;
    const AdvanceResult result = integrator_->advance(t_stop);
    t_ = integrator_->time();
    y_[0] = integrator_->state()[0];
    y_[1] = integrator_->state()[1];
    if (!std::isfinite(y_[0]) || !std::isfinite(y_[1])) {
      throw RunFailure("plant state is not finite at t = " + std::to_string(t_) + " s");
    }
    if (result == AdvanceResult::kRoot) {
      const auto& roots = integrator_->roots_found();
      if (roots[kRootStandstill] != 0) {
        y_[1] = 0.0;
        at_rest_ = true;
      }
      if (roots[kRootClutchLock] != 0) clutch_ = ClutchState::kLocked;
      if (roots[kRootClutchSlip] != 0) clutch_ = ClutchState::kSlipping;
      restart = true;
    }
  }
  t_ = t_end_s;  // the loop may end a rounding error short of it
}

TruthSample LongitudinalPlant::truth() const {
  const Forces f = calc_forces(y_[0], y_[1]);
  TruthSample s;
  s.t_s = t_;
  s.distance_m = y_[0];
  s.speed_mps = y_[1];
  s.accel_mps2 = at_rest_ ? 0.0 : f.accel();
  s.mass_kg = params_.body.mass_kg;
  s.grade_rad = f.grade_rad;
  s.engine_speed_radps = f.driveline.engine_speed_radps;
  s.engine_torque_nm = f.driveline.engine_torque_nm;
  s.engine_friction_torque_nm = driveline_.engine().friction_torque(f.driveline.engine_speed_radps);
  s.accelerator_pedal = controls_.accelerator_pedal;
  s.brake_demand = controls_.brake_demand;
  s.gear = driveline_.gearbox().engaged();
  s.clutch_depressed = clutch_ != ClutchState::kLocked;
  s.brake_applied = controls_.brake_demand > 0.0;
  return s;
}

WheelForceRange LongitudinalPlant::wheel_force_range() const {
  const int gear = driveline_.gearbox().engaged();
  const double wheel_speed = y_[1] / params_.body.wheel_radius_m;
  const double r = params_.body.wheel_radius_m;
  return {driveline_.evaluate(clutch_, gear, wheel_speed, 0.0).wheel_torque_nm / r,
          driveline_.evaluate(clutch_, gear, wheel_speed, 1.0).wheel_torque_nm / r};
}

}  // namespace wb
