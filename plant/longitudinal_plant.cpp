#include "plant/longitudinal_plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "core/units.hpp"
#include "plant/road_position.hpp"

namespace wb {
namespace {

// Root indices; each fires when its function falls to 0.
constexpr std::uint32_t kRootStandstill = 0;     // v falls to 0
constexpr std::uint32_t kRootClutchLock = 1;     // a slipping clutch reaches launch speed (launch − ω_in falls to 0)
constexpr std::uint32_t kRootEngineIdle = 2;     // a locked clutch would drag the engine below idle (ω_in − idle)
constexpr std::uint32_t kRootCouplingEnter = 3;  // the trailer takes up the play (p/2 − |x| falls to 0)
constexpr std::uint32_t kRootCouplingLeave = 4;  // the coupling enters its play again (|x| − p/2)
constexpr std::uint32_t kRootBreakaway = 5;      // at rest, the drive beats what holds the vehicle
constexpr std::size_t kRootCount = 6;
// A lagged demand this close to the pedal has settled.
constexpr double kSettledLag = 1e-9;
// A span shorter than this (a shift ending a hair before the tick) is stepped over [s].
constexpr double kNegligibleSpan_s = 1e-9;
// Largest |λ·h| of a step: about 12 steps per period of the fastest mode, RK4's error per period
// below 1e-4 of its amplitude.
constexpr double kMaxStepPhase = 0.5;

bool fired(const AdvanceOutcome& outcome, std::uint32_t root) { return (outcome.events >> root & 1u) != 0; }

}  // namespace

// Which states the plant carries, and where; -1 for a part it does not simulate.
struct LongitudinalPlant::Layout {
  static constexpr int kS = 0;
  static constexpr int kV = 1;
  int lag = -1;       // lagged demand d
  int input = -1;     // gearbox input speed ω_in
  int twist = -1;     // shaft twist φ at the wheels
  int slip = -1;      // tyre slip κ
  int offset = -1;    // trailer offset x = s − s_t (0: the middle of the play)
  int trailer_v = -1; // trailer speed v_t
  int energy = -1;    // first of the EnergyLedger terms (to_array order)
  std::size_t count = 2;

  Layout(const VehicleParams& p, const Powertrain& powertrain, const RunningGear& gear, const PlantOptions& o) {
    const bool full = o.model == DrivelineModel::kFull;
    const auto take = [this](int& index, std::size_t n = 1) {
      index = static_cast<int>(count);
      count += n;
    };
    if (powertrain.lagged()) take(lag);
    if (powertrain.compliant(PowertrainMode{1, ClutchState::kLocked})) {
      take(input);
      take(twist);
    }
    if (full && gear.slips()) take(slip);
    if (full && p.trailer) {
      take(offset);
      take(trailer_v);
    }
    if (o.track_energy) take(energy, kEnergyLedgerTerms);
    WB_CHECK(count <= kMaxStates, "the plant has more states than the integrator holds");
  }
  bool trailer_dynamic() const { return offset >= 0; }
};

// Everything the right-hand side, the truth and the energy ledger need at one state.
struct LongitudinalPlant::Evaluation {
  double grade_rad = 0.0;
  double slip = 0.0;               // κ
  double wheel_speed = 0.0;        // ω_w
  double input_speed = 0.0;        // ω_in
  double pm_speed = 0.0;           // ω_pm
  double pm_torque = 0.0;          // T_pm at the shaft, regeneration included
  double wheel_torque = 0.0;       // torque on the driven wheels (T_w rigid, T_s compliant)
  double rot_inertia = 0.0;        // J_rot turning with the wheels, at the wheel axis
  double twist_rate = 0.0;         // φ̇
  double input_accel = 0.0;        // ω̇_in
  double slip_rate = 0.0;          // κ̇
  double lag_rate = 0.0;           // ḋ
  double rolling_n = 0.0, aero_n = 0.0, grade_n = 0.0, brake_n = 0.0, retarder_n = 0.0, regen_n = 0.0;
  double coupling_n = 0.0;         // F_c, positive pulling the trailer
  double cornering_n = 0.0;        // cornering resistance (running_gear.hpp)
  double trailer_rolling_n = 0.0, trailer_cornering_n = 0.0, trailer_grade_n = 0.0, trailer_brake_n = 0.0;
  double mass_kg = 0.0;            // the body the driveline pushes (with a rigid trailer)
  double effective_mass_kg = 0.0;
  double accel = 0.0, trailer_accel = 0.0;
  double contact_force_n = 0.0;    // tyre force at the road
};

LongitudinalPlant::LongitudinalPlant(const VehicleParams& params, const Road& road, const PlantOptions& options)
    : params_((params.validate(), params)),
      road_(road),
      geometry_(road),
      options_(options),
      running_gear_(make_running_gear(params_.running_gear)),
      radius_m_(running_gear_->radius_m()),
      wheel_inertia_kgm2_(running_gear_->inertia_kgm2()),
      powertrain_(params_.driveline, options.model == DrivelineModel::kFull, options.model == DrivelineModel::kFull, radius_m_),
      layout_(std::make_unique<const Layout>(params_, powertrain_, *running_gear_, options_)),
      integrator_(*this) {
  require_in("plant.max_step_s", options.max_step_s, Interval::open_closed(0.0, 0.01));
  reset(0.0, 0.0, 0.0);
}

LongitudinalPlant::~LongitudinalPlant() = default;

std::size_t LongitudinalPlant::state_count() const { return layout_->count; }
std::size_t LongitudinalPlant::root_count() const { return kRootCount; }

double LongitudinalPlant::input_speed_radps(const double* y, const Mode& mode) const {
  if (compliant(mode)) return y[layout_->input];
  if (mode.gear == 0) return 0.0;
  const double slip = layout_->slip >= 0 ? y[layout_->slip] : 0.0;
  return powertrain_.driveline().overall_ratio(mode.gear) * y[Layout::kV] * (1.0 + slip) / radius_m_;
}

void LongitudinalPlant::reset(double t_s, double distance_m, double speed_mps) {
  t_ = t_s;
  y_.fill(0.0);
  y_[Layout::kS] = distance_m;
  y_[Layout::kV] = speed_mps;
  if (layout_->trailer_dynamic()) y_[layout_->trailer_v] = speed_mps;
  if (layout_->lag >= 0) y_[layout_->lag] = controls_.accelerator_pedal;
  at_rest_ = speed_mps <= 0.0;
  in_contact_ = false;
  mode_.gear = powertrain_.driveline().gearbox().engaged();
  mode_.clutch = select_clutch_state(y_.data(), mode_.gear);
  if (compliant(mode_)) y_[layout_->input] = powertrain_.driveline().overall_ratio(mode_.gear) * speed_mps / radius_m_;
}

ClutchState LongitudinalPlant::select_clutch_state(const double* y, int gear) const {
  const bool stays = mode_.clutch == ClutchState::kLocked && mode_.gear == gear;
  const double input_locked = stays ? input_speed_radps(y, mode_) : 0.0;
  const double input_in_gear = gear > 0 && !stays ? input_speed_radps(y, Mode{gear, ClutchState::kOpen}) : 0.0;
  return powertrain_.select_clutch(mode_, gear, controls_, input_locked, input_in_gear);
}

LongitudinalPlant::Evaluation LongitudinalPlant::evaluate(const double* y, EnergyLedger* power) const {
  const Layout& L = *layout_;
  const BodyParams& body = params_.body;
  const double s = y[Layout::kS];
  const double v = y[Layout::kV];
  const double r = radius_m_;
  Evaluation e;
  e.grade_rad = road_.grade_rad(s);
  const Surface& surface = road_.surface(s);
  if (e.grade_rad != slope_.grade_rad) slope_ = {e.grade_rad, std::sin(e.grade_rad), std::cos(e.grade_rad)};
  const double cos_g = slope_.cos, sin_g = slope_.sin;
  e.slip = L.slip >= 0 ? y[L.slip] : 0.0;
  const double q = (1.0 + e.slip) / r;
  e.wheel_speed = q * v;
  if (L.lag >= 0) e.lag_rate = powertrain_.lag_rate(y[L.lag], controls_.accelerator_pedal);
  e.input_speed = input_speed_radps(y, mode_);

  // Bodies: the powered unit, with the trailer when it is rigid.
  const bool trailer_dynamic = L.trailer_dynamic();
  const TrailerParams* trailer = params_.trailer ? &*params_.trailer : nullptr;
  e.mass_kg = body.mass_kg + (trailer && !trailer_dynamic ? trailer->mass_kg : 0.0);
  const double curvature = road_.curvature_per_m(s);
  const bool cornering = curvature != 0.0;  // most of most roads is straight: no call for a zero
  const double normal_n = body.mass_kg * kGravity * cos_g;
  e.rolling_n = running_gear_->resistance_coefficient(v, surface) * normal_n;
  if (cornering) e.cornering_n = running_gear_->cornering_coefficient(v, curvature, surface) * normal_n;
  e.grade_n = e.mass_kg * kGravity * sin_g;
  const double air_mps = v + road_.headwind_mps(s);  // the air's speed against the vehicle
  e.aero_n = 0.5 * body.air_density_kgpm3 * body.drag_area_m2 * air_mps * std::abs(air_mps);
  double trailer_v = v;
  if (trailer) {
    if (trailer_dynamic) trailer_v = y[L.trailer_v];
    const double f_t = (trailer->rolling_resistance_coeff + trailer->rolling_resistance_per_mps * std::abs(trailer_v)) * surface.tyre_factor;
    const double trailer_normal_n = trailer->mass_kg * kGravity * cos_g;
    e.trailer_rolling_n = f_t * trailer_normal_n;
    // The trailer's tyres corner as the tractor's (one cornering coefficient for the combination).
    if (cornering) e.trailer_cornering_n = running_gear_->cornering_coefficient(trailer_v, curvature, surface) * trailer_normal_n;
    if (trailer_dynamic) {
      e.trailer_grade_n = trailer->mass_kg * kGravity * sin_g;
    } else {
      e.rolling_n += e.trailer_rolling_n;
      e.cornering_n += e.trailer_cornering_n;
      e.trailer_rolling_n = e.trailer_cornering_n = 0.0;
    }
  }

  // The powertrain: prime mover, clutch, shafts and the brake blend.
  PowertrainInputs in;
  in.demand = L.lag >= 0 ? std::clamp(y[L.lag], 0.0, 1.0) : controls_.accelerator_pedal;
  in.input_speed_radps = e.input_speed;
  in.twist_rad = L.twist >= 0 ? y[L.twist] : 0.0;
  in.wheel_speed_radps = e.wheel_speed;
  in.speed_mps = v;
  in.accessory_nm = accessory_nm_;
  in.brake_demand_n = controls_.brake_demand * params_.total_brake_force_n();
  const PowertrainForces f = powertrain_.evaluate(mode_, controls_, in, power);
  e.pm_speed = f.pm_speed;
  e.pm_torque = f.pm_torque;
  e.wheel_torque = f.wheel_torque;
  e.twist_rate = f.twist_rate;
  e.input_accel = f.input_accel;
  e.regen_n = f.regen_n;
  e.retarder_n = f.retarder_n;
  e.rot_inertia = wheel_inertia_kgm2_ + f.inertia_kgm2;
  if (trailer && !trailer_dynamic) e.rot_inertia += trailer->wheel_inertia_kgm2;  // its wheels roll with the body
  const double trailer_brake_share = trailer ? trailer->max_brake_force_n / params_.total_brake_force_n() : 0.0;
  e.brake_n = f.friction_n * (trailer_dynamic ? 1.0 - trailer_brake_share : 1.0);
  e.trailer_brake_n = trailer_dynamic ? f.friction_n * trailer_brake_share : 0.0;

  // Tyre slip follows its steady value for the driving force at the load on the driven wheels.
  if (L.slip >= 0) {
    const double total_mass = params_.total_mass_kg();
    double load = body.driven_axle_load_share * total_mass * kGravity * cos_g;
    if (body.wheelbase_m > 0.0) load += total_mass * (last_accel_mps2_ + kGravity * sin_g) * body.cg_height_m / body.wheelbase_m;
    const double steady = running_gear_->steady_slip(e.wheel_torque / r, std::max(load, 0.0));
    e.slip_rate = std::max(v, 0.0) / running_gear_->relaxation_length_m() * (steady - e.slip);
  }

  // The trailer on its coupling.
  if (trailer_dynamic) {
    const double x = y[L.offset], rate = v - trailer_v;
    const double gap = std::abs(x) - 0.5 * trailer->coupling_play_m;
    if (trailer->coupling_play_m == 0.0) {  // no play: a spring and damper through zero
      e.coupling_n = trailer->coupling_stiffness_n_per_m * x + trailer->coupling_damping_ns_per_m * rate;
    } else if (in_contact_ && gap > 0.0) {  // the damper cannot pull the parts into contact
      const double side = x >= 0.0 ? 1.0 : -1.0;
      e.coupling_n = side * std::max(0.0, trailer->coupling_stiffness_n_per_m * gap + trailer->coupling_damping_ns_per_m * rate * side);
    }
    e.trailer_accel = (e.coupling_n - e.trailer_rolling_n - e.trailer_cornering_n - e.trailer_grade_n - e.trailer_brake_n) /
                      (trailer->mass_kg + trailer->wheel_inertia_kgm2 / (r * r));
  }

  // The body: m·v̇ = F_x − resistances, F_x from the wheels' torque less their inertia.
  e.effective_mass_kg = e.mass_kg + e.rot_inertia * q / r;
  const double pull = e.wheel_torque / r - e.rot_inertia * v * e.slip_rate / (r * r);
  const double resistances = e.rolling_n + e.cornering_n + e.aero_n + e.grade_n + e.brake_n + e.retarder_n + e.coupling_n;
  e.accel = (pull - resistances) / e.effective_mass_kg;
  e.contact_force_n = e.mass_kg * e.accel + resistances;

  if (power) {  // the powertrain's terms are in already
    EnergyLedger& p = *power;
    p.tyre_slip_j = e.contact_force_n * v * e.slip;
    p.rolling_j = e.rolling_n * v + e.trailer_rolling_n * trailer_v;
    p.cornering_j = e.cornering_n * v + e.trailer_cornering_n * trailer_v;
    p.aero_j = e.aero_n * v;
    p.friction_brakes_j = e.brake_n * v + e.trailer_brake_n * trailer_v;
    p.retarder_j = e.retarder_n * v;
    const double gap = trailer_dynamic ? std::abs(y[L.offset]) - 0.5 * trailer->coupling_play_m : 0.0;
    if (e.coupling_n != 0.0 && gap > 0.0) {  // what the coupling takes less what its spring stores
      const double spring_n = (y[L.offset] >= 0.0 ? 1.0 : -1.0) * trailer->coupling_stiffness_n_per_m * gap;
      p.coupling_damping_j = (e.coupling_n - spring_n) * (v - trailer_v);
    }
    p.potential_j = e.grade_n * v + e.trailer_grade_n * trailer_v;
  }
  return e;
}

void LongitudinalPlant::calc_derivatives(double /*t*/, const double* y, double* ydot) const {
  const Layout& L = *layout_;
  const bool with_energy = L.energy >= 0;
  EnergyLedger power;
  const Evaluation e = evaluate(y, with_energy ? &power : nullptr);
  // At rest the brakes and the rolling resistance hold the body (and the trailer) still; the
  // driveline behind it moves: the lag follows the pedal, the input winds the shafts up.
  const bool moving = !at_rest_;
  ydot[Layout::kS] = y[Layout::kV];
  ydot[Layout::kV] = moving ? e.accel : 0.0;
  if (L.lag >= 0) ydot[L.lag] = e.lag_rate;
  if (L.input >= 0) {
    const bool active = compliant(mode_);
    ydot[L.input] = active ? e.input_accel : 0.0;
    ydot[L.twist] = active ? e.twist_rate : 0.0;
  }
  if (L.slip >= 0) ydot[L.slip] = moving ? e.slip_rate : 0.0;
  if (L.trailer_dynamic()) {
    ydot[L.offset] = y[Layout::kV] - y[L.trailer_v];
    ydot[L.trailer_v] = moving ? e.trailer_accel : 0.0;
  }
  if (with_energy) {
    EnergyLedgerTerms rates = to_terms(power);
    rates.back() = 0.0;  // discrete_j changes only at events
    std::copy(rates.begin(), rates.end(), ydot + L.energy);
  }
}

void LongitudinalPlant::calc_roots(double /*t*/, const double* y, double* g) const {
  const double input = input_speed_radps(y, mode_);
  g[kRootStandstill] = at_rest_ ? 1.0 : y[Layout::kV];
  g[kRootBreakaway] = at_rest_ ? hold_margin_n(y) : 1.0;
  g[kRootClutchLock] = powertrain_.clutch_lock_root(mode_, input);
  g[kRootEngineIdle] = powertrain_.engine_idle_root(mode_, controls_, input);
  g[kRootCouplingEnter] = g[kRootCouplingLeave] = 1.0;
  if (layout_->trailer_dynamic() && params_.trailer->coupling_play_m > 0.0) {
    const double gap = std::abs(y[layout_->offset]) - 0.5 * params_.trailer->coupling_play_m;
    if (in_contact_) g[kRootCouplingLeave] = gap; else g[kRootCouplingEnter] = -gap;
  }
}

double LongitudinalPlant::kinetic_energy_j(const double* y, const Mode& mode) const {
  const Layout& L = *layout_;
  const double v = y[Layout::kV];
  const double r = radius_m_;
  const double slip = L.slip >= 0 ? y[L.slip] : 0.0;
  const double wheel = v * (1.0 + slip) / r;
  double energy = 0.5 * params_.body.mass_kg * v * v + 0.5 * wheel_inertia_kgm2_ * wheel * wheel;
  if (compliant(mode)) {
    energy += powertrain_.kinetic_energy_j(mode, y[L.input], y[L.twist]);
  } else if (mode.gear > 0) {
    energy += powertrain_.kinetic_energy_j(mode, powertrain_.driveline().overall_ratio(mode.gear) * wheel, 0.0);
  }
  if (params_.trailer) {
    const TrailerParams& t = *params_.trailer;
    const double vt = L.trailer_dynamic() ? y[L.trailer_v] : v;
    energy += 0.5 * (t.mass_kg + t.wheel_inertia_kgm2 / (r * r)) * vt * vt;
    if (L.trailer_dynamic()) {
      const double gap = std::max(0.0, std::abs(y[L.offset]) - 0.5 * t.coupling_play_m);
      energy += 0.5 * t.coupling_stiffness_n_per_m * gap * gap;
    }
  }
  return energy;
}

double LongitudinalPlant::kinetic_energy_j() const { return kinetic_energy_j(y_.data(), mode_); }

EnergyLedger LongitudinalPlant::energy() const {
  return layout_->energy < 0 ? EnergyLedger{} : from_terms(y_.data() + layout_->energy);
}

// What a change of the discrete state moved in or out of the kinetic energy at once.
void LongitudinalPlant::book_discrete(double energy_before_j) {
  if (layout_->energy >= 0) y_[static_cast<std::size_t>(layout_->energy) + kEnergyLedgerTerms - 1] += kinetic_energy_j() - energy_before_j;
}

// Applies a new gear and clutch state at the current time and sets up the states of the new topology.
void LongitudinalPlant::change_mode(const Mode& mode) {
  if (mode.gear == mode_.gear && mode.clutch == mode_.clutch) return;
  const double before = kinetic_energy_j();
  const bool was_compliant = compliant(mode_);
  mode_ = mode;
  if (layout_->input >= 0) {
    if (!compliant(mode_)) {
      y_[layout_->twist] = 0.0;  // an open driveline unwinds: the shafts' energy leaves at once
    } else if (!was_compliant) {  // joins: the input turns with the wheels, the shafts relaxed
      y_[layout_->input] = input_speed_radps(y_.data(), Mode{mode_.gear, ClutchState::kOpen});
      y_[layout_->twist] = 0.0;
    }
  }
  book_discrete(before);
}

void LongitudinalPlant::set_rest() {
  const double before = kinetic_energy_j();
  y_[Layout::kV] = 0.0;
  if (layout_->slip >= 0) y_[layout_->slip] = 0.0;
  if (layout_->trailer_dynamic()) y_[layout_->trailer_v] = 0.0;  // the brakes hold the trailer too
  if (compliant(mode_)) {
    y_[layout_->input] = 0.0;
    y_[layout_->twist] = 0.0;
  }
  at_rest_ = true;
  book_discrete(before);
}

double LongitudinalPlant::hold_margin_n(const double* y) const {
  std::array<double, kMaxStates> at_rest;
  std::copy(y, y + layout_->count, at_rest.begin());
  at_rest[Layout::kV] = 0.0;
  const Evaluation e = evaluate(at_rest.data(), nullptr);
  const double hold = e.rolling_n + e.trailer_rolling_n + e.cornering_n + e.trailer_cornering_n + e.brake_n + e.trailer_brake_n + e.retarder_n;
  return hold - (e.wheel_torque / radius_m_ - e.grade_n - e.trailer_grade_n);
}

bool LongitudinalPlant::rest_is_steady() {
  if (compliant(mode_) || (options_.track_energy && mode_.connected())) return false;
  if (layout_->lag < 0) return true;
  double& lag = y_[static_cast<std::size_t>(layout_->lag)];
  if (std::abs(lag - controls_.accelerator_pedal) > kSettledLag) return false;
  lag = controls_.accelerator_pedal;  // settled: nothing left to integrate
  return true;
}

double LongitudinalPlant::step_limit_s() const {
  // The fastest eigenvalue of the mode decides the step: the shaft mode of the two inertias, the
  // trailer on its coupling, the torque lag and the slip relaxation.
  double rate = 0.0;
  const double r = radius_m_;
  const double m = params_.body.mass_kg;
  if (compliant(mode_)) {
    const auto [k, c] = powertrain_.shaft_mode(mode_, m * r * r + wheel_inertia_kgm2_);
    rate = std::max(rate, mode_step_rate(k, c));
  }
  if (layout_->trailer_dynamic()) {
    const TrailerParams& t = *params_.trailer;
    const double inverse = 1.0 / m + 1.0 / t.mass_kg;
    rate = std::max(rate, mode_step_rate(t.coupling_stiffness_n_per_m * inverse, t.coupling_damping_ns_per_m * inverse));
  }
  if (layout_->lag >= 0) rate = std::max(rate, 1.0 / powertrain_.driveline().prime_mover().torque_lag_s());
  if (layout_->slip >= 0) rate = std::max(rate, std::max(y_[Layout::kV], 0.0) / running_gear_->relaxation_length_m());
  return rate > 0.0 ? std::min(options_.max_step_s, kMaxStepPhase / rate) : options_.max_step_s;
}

void LongitudinalPlant::advance(const Controls& controls, double t_end_s) {
  // RK4 starts afresh at every tick and after every event: a jump of the controls or of the
  // discrete state is taken exactly, with no history to restart.
  Gearbox& gearbox = powertrain_.gearbox();
  controls_ = controls;
  gearbox.request(controls.gear_request, t_);
  while (t_ < t_end_s) {
    gearbox.update(t_);
    change_mode(Mode{gearbox.engaged(), select_clutch_state(y_.data(), gearbox.engaged())});
    const AccessoryLoad& accessories = powertrain_.driveline().accessories();
    accessory_nm_ = accessories.torque_nm(t_);
    double t_stop = std::min(t_end_s, accessories.next_change_s(t_));
    if (gearbox.shifting()) t_stop = std::min(t_stop, gearbox.shift_end_s());
    if (at_rest_) {
      if (hold_margin_n(y_.data()) < 0.0) {
        at_rest_ = false;
      } else if (rest_is_steady()) {
        t_ = t_stop;
        continue;
      }
    }
    if (t_stop - t_ <= kNegligibleSpan_s) {  // a shift ending a hair before the tick: nothing moves in it
      t_ = t_stop;
      continue;
    }
    const AdvanceOutcome outcome = integrator_.advance(t_, y_.data(), t_stop, step_limit_s());
    for (std::size_t i = 0; i < layout_->count; ++i) {
      if (!std::isfinite(y_[i])) throw RunFailure("plant state is not finite at t = " + format_number(t_) + " s");
    }
    if (layout_->slip >= 0 && params_.body.wheelbase_m > 0.0) last_accel_mps2_ = evaluate(y_.data(), nullptr).accel;
    if (outcome.events == 0) continue;
    ++events_;
    if (fired(outcome, kRootStandstill)) set_rest();
    if (fired(outcome, kRootBreakaway)) at_rest_ = false;
    if (fired(outcome, kRootClutchLock)) change_mode(Mode{mode_.gear, ClutchState::kLocked});
    if (fired(outcome, kRootEngineIdle)) {
      change_mode(Mode{mode_.gear, controls_.accelerator_pedal > 0.0 ? ClutchState::kSlipping : ClutchState::kOpen});
    }
    if (fired(outcome, kRootCouplingEnter)) in_contact_ = true;
    if (fired(outcome, kRootCouplingLeave)) in_contact_ = false;
  }
  t_ = t_end_s;  // the loop may end a rounding error short of it
}

TruthSample LongitudinalPlant::truth() const {
  const Evaluation e = evaluate(y_.data(), nullptr);
  TruthSample s;
  s.t_s = t_;
  s.distance_m = y_[Layout::kS];
  s.speed_mps = y_[Layout::kV];
  s.accel_mps2 = at_rest_ ? 0.0 : e.accel;
  s.specific_force_mps2 = s.accel_mps2 + kGravity * std::sin(e.grade_rad);
  s.wheel_speed_radps = e.wheel_speed;
  s.front_wheel_speed_radps = s.speed_mps / radius_m_;  // an undriven wheel rolls without slip here
  s.mass_kg = params_.total_mass_kg();
  s.grade_rad = e.grade_rad;
  s.rolling_resistance_coeff = (e.rolling_n + e.trailer_rolling_n) / (s.mass_kg * kGravity * std::cos(e.grade_rad));
  place_on_road(geometry_, s.distance_m, s);
  powertrain_.report(mode_, controls_, e.pm_speed, e.pm_torque, accessory_nm_, s);
  s.shaft_torque_nm = e.wheel_torque;
  s.retarder_force_n = e.retarder_n;
  s.regen_force_n = e.regen_n;
  s.friction_brake_force_n = e.brake_n + e.trailer_brake_n;
  s.coupling_force_n = e.coupling_n;
  return s;
}

void LongitudinalPlant::change_payload(double delta_kg) {
  WB_CHECK(at_rest_, "a payload changes only while the vehicle stands");
  // Where a scenario's payload is (true_vehicle): a combination's on its trailer. Every force reads
  // the mass anew, and at rest no state holds it.
  double& mass_kg = params_.trailer ? params_.trailer->mass_kg : params_.body.mass_kg;
  WB_CHECK(mass_kg + delta_kg > 0.0, "a payload change would leave no mass");
  mass_kg += delta_kg;
}

WheelForceRange LongitudinalPlant::wheel_force_range() const {
  // The pull at either end of the pedal in the state as it stands, lag and compliance aside.
  const Mode in_gear = mode_.connected() ? mode_ : Mode{mode_.gear, ClutchState::kOpen};
  const double input = mode_.gear > 0 ? input_speed_radps(y_.data(), in_gear) : 0.0;
  const WheelTorqueRange t = powertrain_.wheel_torque_range(mode_, controls_, input, y_[Layout::kV], accessory_nm_);
  return {t.pedal_up_nm / radius_m_, t.pedal_off_nm / radius_m_, t.pedal_down_nm / radius_m_};
}

}  // namespace wb
