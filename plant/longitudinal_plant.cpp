#include "plant/longitudinal_plant.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "core/units.hpp"

namespace wb {
namespace {

// Root indices; each fires when its function falls to 0.
constexpr std::uint32_t kRootStandstill = 0;  // v falls to 0
constexpr std::uint32_t kRootClutchLock = 1;  // a slipping clutch reaches launch speed (launch − ω_e falls to 0)
constexpr std::uint32_t kRootClutchSlip = 2;  // a locked clutch would drag the engine below idle (ω_e − idle falls to 0)
constexpr std::size_t kRootCount = 3;
// Relative margin so a state reached exactly at a root is taken as past it.
constexpr double kRootMargin = 1e-6;
// A span shorter than this (a shift ending a hair before the tick) is stepped over [s].
constexpr double kNegligibleSpan_s = 1e-9;

bool fired(const AdvanceOutcome& outcome, std::uint32_t root) { return (outcome.events >> root & 1u) != 0; }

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
    : params_((params.validate(), params)), road_(road), driveline_(params_.driveline), options_(options),
      integrator_(*this) {
  require_in("plant.max_step_s", options.max_step_s, Interval::open_closed(0.0, 0.01));
  reset(0.0, 0.0, 0.0);
}

void LongitudinalPlant::reset(double t_s, double distance_m, double speed_mps) {
  t_ = t_s;
  y_[0] = distance_m;
  y_[1] = speed_mps;
  at_rest_ = speed_mps <= 0.0;
  clutch_ = select_clutch_state(speed_mps);
}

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

void LongitudinalPlant::calc_derivatives(double /*t*/, const double* y, double* ydot) const {
  ydot[0] = y[1];
  ydot[1] = calc_forces(y[0], y[1]).accel();
}

std::size_t LongitudinalPlant::root_count() const { return kRootCount; }

void LongitudinalPlant::calc_roots(double /*t*/, const double* y, double* g) const {
  const int gear = driveline_.gearbox().engaged();
  const double engine_speed = gear > 0 ? y[1] / params_.body.wheel_radius_m * driveline_.overall_ratio(gear) : 0.0;
  const EngineParams& engine = params_.driveline.engine;
  g[kRootStandstill] = y[1];
  g[kRootClutchLock] = clutch_ == ClutchState::kSlipping ? engine.launch_speed_radps - engine_speed : 1.0;
  g[kRootClutchSlip] = clutch_ == ClutchState::kLocked ? engine_speed - engine.idle_speed_radps : 1.0;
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
  // RK4 starts afresh at every tick and after every event: a jump of the controls or of the
  // discrete state is taken exactly, with no history to restart.
  Gearbox& gearbox = driveline_.gearbox();
  controls_ = controls;
  gearbox.request(controls.gear_request, t_);
  while (t_ < t_end_s) {
    gearbox.update(t_);
    clutch_ = select_clutch_state(y_[1]);
    const double t_stop = gearbox.shifting() ? std::min(t_end_s, gearbox.shift_end_s()) : t_end_s;
    if (at_rest_) {
      if (stays_at_rest()) {
        t_ = t_stop;
        continue;
      }
      at_rest_ = false;
    }
    if (t_stop - t_ <= kNegligibleSpan_s) {  // a shift ending a hair before the tick: nothing moves in it
      t_ = t_stop;
      continue;
    }
    const AdvanceOutcome outcome = integrator_.advance(t_, y_, t_stop, options_.max_step_s);
    if (!std::isfinite(y_[0]) || !std::isfinite(y_[1])) {
      throw RunFailure("plant state is not finite at t = " + std::to_string(t_) + " s");
    }
    if (fired(outcome, kRootStandstill)) {
      y_[1] = 0.0;
      at_rest_ = true;
    }
    if (fired(outcome, kRootClutchLock)) clutch_ = ClutchState::kLocked;
    if (fired(outcome, kRootClutchSlip)) clutch_ = ClutchState::kSlipping;
    if (outcome.events != 0) ++events_;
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
