#include "plant/longitudinal_plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "core/units.hpp"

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
// Relative margin so a state reached exactly at a root is taken as past it.
constexpr double kRootMargin = 1e-6;
// A lagged demand this close to the pedal has settled.
constexpr double kSettledLag = 1e-9;
// A span shorter than this (a shift ending a hair before the tick) is stepped over [s].
constexpr double kNegligibleSpan_s = 1e-9;
// Largest |λ·h| of a step: about 12 steps per period of the fastest mode, RK4's error per period
// below 1e-4 of its amplitude.
constexpr double kMaxStepPhase = 0.5;

// The rate of the mode λ² + c·λ + k = 0 (a spring k and damper c per unit of the two bodies'
// inverse inertias) that sets the step through kMaxStepPhase: |λ| = √k for an oscillating pair;
// half the faster real root of an overdamped one, because RK4 follows a decaying real mode to 2 %
// per step at |λ·h| = 1 (R(−1) = 0.375 against e⁻¹ = 0.368) where an oscillation needs 0.5.
double mode_step_rate(double k, double c) {
  const double discriminant = 0.25 * c * c - k;
  return discriminant <= 0.0 ? std::sqrt(k) : 0.5 * (0.5 * c + std::sqrt(discriminant));
}

bool fired(const AdvanceOutcome& outcome, std::uint32_t root) { return (outcome.events >> root & 1u) != 0; }

// The ledger as integrated states, in one fixed order; discrete_j last (it changes only at events).
constexpr std::size_t kEnergyTerms = 14;
using EnergyArray = std::array<double, kEnergyTerms>;

EnergyArray to_array(const EnergyLedger& e) {
  return {e.prime_mover_j, e.regenerated_j, e.accessories_j, e.clutch_slip_j, e.gears_j, e.shaft_damping_j, e.tyre_slip_j,
          e.rolling_j, e.aero_j, e.friction_brakes_j, e.retarder_j, e.coupling_damping_j, e.potential_j, e.discrete_j};
}

EnergyLedger from_array(const double* a) {
  return {a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11], a[12], a[13]};
}

}  // namespace

double EnergyLedger::losses_j() const {
  return accessories_j + clutch_slip_j + gears_j + shaft_damping_j + tyre_slip_j + rolling_j + aero_j +
         friction_brakes_j + retarder_j + coupling_damping_j;
}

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

  Layout(const VehicleParams& p, const Driveline& driveline, const RunningGear& gear, const PlantOptions& o) {
    const bool full = o.model == DrivelineModel::kFull;
    const auto take = [this](int& index, std::size_t n = 1) {
      index = static_cast<int>(count);
      count += n;
    };
    if (full && driveline.prime_mover().torque_lag_s() > 0.0) take(lag);
    if (full && p.driveline.shafts.compliant()) {
      take(input);
      take(twist);
    }
    if (full && gear.slips()) take(slip);
    if (full && p.trailer) {
      take(offset);
      take(trailer_v);
    }
    if (o.track_energy) take(energy, kEnergyTerms);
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
  double input_torque = 0.0;       // T_in into the gearbox
  double clutch_torque = 0.0;      // T_c while slipping
  double wheel_torque = 0.0;       // torque on the driven wheels (T_w rigid, T_s compliant)
  double rot_inertia = 0.0;        // J_rot turning with the wheels, at the wheel axis
  double twist_rate = 0.0;         // φ̇
  double input_accel = 0.0;        // ω̇_in
  double slip_rate = 0.0;          // κ̇
  double lag_rate = 0.0;           // ḋ
  double rolling_n = 0.0, aero_n = 0.0, grade_n = 0.0, brake_n = 0.0, retarder_n = 0.0, regen_n = 0.0;
  double coupling_n = 0.0;         // F_c, positive pulling the trailer
  double trailer_rolling_n = 0.0, trailer_grade_n = 0.0, trailer_brake_n = 0.0;
  double mass_kg = 0.0;            // the body the driveline pushes (with a rigid trailer)
  double effective_mass_kg = 0.0;
  double accel = 0.0, trailer_accel = 0.0;
  double contact_force_n = 0.0;    // tyre force at the road
};

LongitudinalPlant::LongitudinalPlant(const VehicleParams& params, const Road& road, const PlantOptions& options)
    : params_((params.validate(), params)),
      road_(road),
      driveline_(params_.driveline),
      running_gear_(make_running_gear(params_.running_gear)),
      radius_m_(running_gear_->radius_m()),
      wheel_inertia_kgm2_(running_gear_->inertia_kgm2()),
      options_(options),
      layout_(std::make_unique<const Layout>(params_, driveline_, *running_gear_, options_)),
      integrator_(*this) {
  require_in("plant.max_step_s", options.max_step_s, Interval::open_closed(0.0, 0.01));
  reset(0.0, 0.0, 0.0);
}

LongitudinalPlant::~LongitudinalPlant() = default;

std::size_t LongitudinalPlant::state_count() const { return layout_->count; }
std::size_t LongitudinalPlant::root_count() const { return kRootCount; }

bool LongitudinalPlant::compliant(const Mode& mode) const { return layout_->input >= 0 && mode.connected(); }

double LongitudinalPlant::input_speed_radps(const double* y, const Mode& mode) const {
  if (compliant(mode)) return y[layout_->input];
  if (mode.gear == 0) return 0.0;
  const double slip = layout_->slip >= 0 ? y[layout_->slip] : 0.0;
  return driveline_.overall_ratio(mode.gear) * y[Layout::kV] * (1.0 + slip) / radius_m_;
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
  mode_.gear = driveline_.gearbox().engaged();
  mode_.clutch = select_clutch_state(y_.data(), mode_.gear);
  if (compliant(mode_)) y_[layout_->input] = driveline_.overall_ratio(mode_.gear) * speed_mps / radius_m_;
}

ClutchState LongitudinalPlant::select_clutch_state(const double* y, int gear) const {
  if (gear == 0 || controls_.clutch_depressed) return ClutchState::kOpen;
  const std::optional<ClutchParams>& clutch = params_.driveline.clutch;
  if (!clutch) return ClutchState::kLocked;  // an electric drive: connected whenever in gear
  // The speed the gearbox input has (locked, in the same gear) or would have with the clutch locked.
  const bool stays = mode_.clutch == ClutchState::kLocked && mode_.gear == gear;
  const double input = stays ? input_speed_radps(y, mode_) : input_speed_radps(y, Mode{gear, ClutchState::kOpen});
  const double threshold = stays ? driveline_.prime_mover().idle_speed_radps() : clutch->launch_speed_radps;
  if (input >= threshold * (1.0 - kRootMargin)) return ClutchState::kLocked;
  // Below it: a launch slips the clutch while the driver asks for torque; with the pedal up the
  // driver (or the automated clutch) keeps it open rather than drag the engine below idle.
  return controls_.accelerator_pedal > 0.0 ? ClutchState::kSlipping : ClutchState::kOpen;
}

LongitudinalPlant::Evaluation LongitudinalPlant::evaluate(const double* y, EnergyLedger* power) const {
  const Layout& L = *layout_;
  const BodyParams& body = params_.body;
  const PrimeMover& mover = driveline_.prime_mover();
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
  const int gear = mode_.gear;
  const bool is_connected = mode_.connected();
  const bool is_compliant = compliant(mode_);
  const double ratio = gear > 0 ? driveline_.overall_ratio(gear) : 0.0;
  const double demand = L.lag >= 0 ? std::clamp(y[L.lag], 0.0, 1.0) : controls_.accelerator_pedal;
  if (L.lag >= 0) e.lag_rate = (controls_.accelerator_pedal - y[L.lag]) / mover.torque_lag_s();
  e.input_speed = input_speed_radps(y, mode_);

  // Bodies: the powered unit, with the trailer when it is rigid.
  const bool trailer_dynamic = L.trailer_dynamic();
  const TrailerParams* trailer = params_.trailer ? &*params_.trailer : nullptr;
  e.mass_kg = body.mass_kg + (trailer && !trailer_dynamic ? trailer->mass_kg : 0.0);
  e.rolling_n = running_gear_->resistance_coefficient(v, surface) * body.mass_kg * kGravity * cos_g;
  e.grade_n = e.mass_kg * kGravity * sin_g;
  e.aero_n = 0.5 * body.air_density_kgpm3 * body.drag_area_m2 * v * std::abs(v);
  double trailer_v = v;
  if (trailer) {
    if (trailer_dynamic) trailer_v = y[L.trailer_v];
    const double f_t = (trailer->rolling_resistance_coeff + trailer->rolling_resistance_per_mps * std::abs(trailer_v)) * surface.tyre_factor;
    e.trailer_rolling_n = f_t * trailer->mass_kg * kGravity * cos_g;
    if (trailer_dynamic) {
      e.trailer_grade_n = trailer->mass_kg * kGravity * sin_g;
    } else {
      e.rolling_n += e.trailer_rolling_n;
      e.trailer_rolling_n = 0.0;
    }
  }

  // Brakes: the endurance brake (regeneration or retarder) first, the friction brakes the rest.
  const double demanded_n = controls_.brake_demand * params_.total_brake_force_n();
  double& regen_n = e.regen_n;  // braking force the motor takes at the wheels
  double coast_nm = 0.0; // the motor's coast regeneration at its shaft
  const double regen_share = is_connected ? driveline_.regen_share(v) : 0.0;
  if (regen_share > 0.0) {
    // Released pedal: the coast torque; the brake pedal's share comes from what capacity is left.
    const double capacity_nm = mover.regen_capacity_nm(e.input_speed) * regen_share;
    if (controls_.accelerator_pedal <= 0.0) coast_nm = std::min(params_.driveline.regen->coast_torque_nm * regen_share, capacity_nm);
    const double left_n = -driveline_.wheel_torque_nm(-(capacity_nm - coast_nm), gear) / r;  // at the wheels, losses taken
    regen_n = std::min(demanded_n, left_n);
  }
  e.retarder_n = std::min(demanded_n - regen_n, driveline_.retarder_capacity_nm(e.wheel_speed) / r);
  const double friction_n = demanded_n - regen_n - e.retarder_n;
  const double trailer_brake_share = trailer ? trailer->max_brake_force_n / params_.total_brake_force_n() : 0.0;
  e.brake_n = friction_n * (trailer_dynamic ? 1.0 - trailer_brake_share : 1.0);
  e.trailer_brake_n = trailer_dynamic ? friction_n * trailer_brake_share : 0.0;

  // Prime mover and clutch.
  const double regen_nm = regen_n > 0.0 ? driveline_.input_torque_nm(-regen_n * r, gear) : 0.0;  // ≤ 0 at the shaft
  const double accessory = accessory_nm_;
  const double gb = params_.driveline.gearbox.inertia_kgm2;
  const double j_pm = mover.inertia_kgm2();
  switch (mode_.clutch) {
    case ClutchState::kLocked:
      e.pm_speed = e.input_speed;
      e.pm_torque = mover.shaft_torque_nm(e.pm_speed, demand) + regen_nm - coast_nm;
      e.input_torque = e.pm_torque - accessory;
      break;
    case ClutchState::kSlipping: {
      e.pm_speed = params_.driveline.clutch->launch_speed_radps;  // the driver holds launch speed
      e.pm_torque = mover.shaft_torque_nm(e.pm_speed, demand);
      e.clutch_torque = std::max(0.0, e.pm_torque - accessory);
      e.input_torque = e.clutch_torque;
      break;
    }
    case ClutchState::kOpen: {
      const Gearbox& box = driveline_.gearbox();
      e.pm_speed = mover.idle_speed_radps();
      if (box.shifting()) {  // the driver matches revs to the gear being engaged
        e.pm_speed = std::max(e.pm_speed, e.wheel_speed * driveline_.overall_ratio(box.target()));
      }
      e.pm_torque = accessory;  // the idle governor covers the accessories
      break;
    }
  }

  // The driveline's pull on the wheels.
  const double j_input = (mode_.clutch == ClutchState::kLocked ? j_pm : 0.0) + gb;
  if (is_compliant) {
    const ShaftParams& shaft = params_.driveline.shafts;
    e.twist_rate = e.input_speed / ratio - e.wheel_speed;
    e.wheel_torque = shaft.stiffness_nm_per_rad * y[L.twist] + shaft.damping_nms_per_rad * e.twist_rate;
    e.input_accel = (e.input_torque - driveline_.input_torque_nm(e.wheel_torque, gear)) / j_input;
    e.rot_inertia = wheel_inertia_kgm2_;
  } else if (is_connected) {
    e.wheel_torque = driveline_.wheel_torque_nm(e.input_torque, gear);
    e.rot_inertia = wheel_inertia_kgm2_ + j_input * ratio * ratio;
  } else {
    e.rot_inertia = wheel_inertia_kgm2_ + (gear > 0 ? gb * ratio * ratio : 0.0);
  }

  // Tyre slip follows its steady value for the driving force at the load on the driven wheels.
  if (L.slip >= 0) {
    const double total_mass = params_.total_mass_kg();
    double load = body.driven_axle_load_share * total_mass * kGravity * cos_g;
    if (body.cg_height_m > 0.0) load += total_mass * (last_accel_mps2_ + kGravity * sin_g) * body.cg_height_m / body.wheelbase_m;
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
    e.trailer_accel = (e.coupling_n - e.trailer_rolling_n - e.trailer_grade_n - e.trailer_brake_n) / trailer->mass_kg;
  }

  // The body: m·v̇ = F_x − resistances, F_x from the wheels' torque less their inertia.
  e.effective_mass_kg = e.mass_kg + e.rot_inertia * q / r;
  const double pull = e.wheel_torque / r - e.rot_inertia * v * e.slip_rate / (r * r);
  e.accel = (pull - e.rolling_n - e.aero_n - e.grade_n - e.brake_n - e.retarder_n - e.coupling_n) / e.effective_mass_kg;
  e.contact_force_n = e.mass_kg * e.accel + e.rolling_n + e.aero_n + e.grade_n + e.brake_n + e.retarder_n + e.coupling_n;

  if (power) {
    EnergyLedger& p = *power;
    if (is_connected) {
      p.prime_mover_j = (mode_.clutch == ClutchState::kSlipping ? e.clutch_torque + accessory : e.pm_torque) * e.pm_speed;
      p.regenerated_j = std::max(0.0, -p.prime_mover_j);
      p.accessories_j = accessory * e.pm_speed;
      p.clutch_slip_j = e.clutch_torque * (e.pm_speed - e.input_speed);
      p.gears_j = is_compliant ? (driveline_.input_torque_nm(e.wheel_torque, gear) - e.wheel_torque / ratio) * e.input_speed
                            : e.input_torque * e.input_speed - e.wheel_torque * e.wheel_speed;
    }
    if (is_compliant) p.shaft_damping_j = params_.driveline.shafts.damping_nms_per_rad * e.twist_rate * e.twist_rate;
    p.tyre_slip_j = e.contact_force_n * v * e.slip;
    p.rolling_j = e.rolling_n * v + e.trailer_rolling_n * trailer_v;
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
    EnergyArray rates = to_array(power);
    rates.back() = 0.0;  // discrete_j changes only at events
    std::copy(rates.begin(), rates.end(), ydot + L.energy);
  }
}

void LongitudinalPlant::calc_roots(double /*t*/, const double* y, double* g) const {
  const double input = input_speed_radps(y, mode_);
  g[kRootStandstill] = at_rest_ ? 1.0 : y[Layout::kV];
  g[kRootBreakaway] = at_rest_ ? hold_margin_n(y) : 1.0;
  g[kRootClutchLock] = mode_.clutch == ClutchState::kSlipping ? params_.driveline.clutch->launch_speed_radps - input : 1.0;
  const double idle = driveline_.prime_mover().idle_speed_radps();
  g[kRootEngineIdle] = mode_.clutch == ClutchState::kLocked && params_.driveline.clutch && idle > 0.0 ? input - idle : 1.0;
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
  const double gb = params_.driveline.gearbox.inertia_kgm2;
  const double j_input = (mode.clutch == ClutchState::kLocked ? driveline_.prime_mover().inertia_kgm2() : 0.0) + gb;
  if (compliant(mode)) {
    energy += 0.5 * j_input * y[L.input] * y[L.input] + 0.5 * params_.driveline.shafts.stiffness_nm_per_rad * y[L.twist] * y[L.twist];
  } else if (mode.gear > 0) {
    const double input = driveline_.overall_ratio(mode.gear) * wheel;
    energy += 0.5 * (mode.connected() ? j_input : gb) * input * input;
  }
  if (params_.trailer) {
    const TrailerParams& t = *params_.trailer;
    const double vt = L.trailer_dynamic() ? y[L.trailer_v] : v;
    energy += 0.5 * t.mass_kg * vt * vt;
    if (L.trailer_dynamic()) {
      const double gap = std::max(0.0, std::abs(y[L.offset]) - 0.5 * t.coupling_play_m);
      energy += 0.5 * t.coupling_stiffness_n_per_m * gap * gap;
    }
  }
  return energy;
}

double LongitudinalPlant::kinetic_energy_j() const { return kinetic_energy_j(y_.data(), mode_); }

EnergyLedger LongitudinalPlant::energy() const {
  return layout_->energy < 0 ? EnergyLedger{} : from_array(y_.data() + layout_->energy);
}

// What a change of the discrete state moved in or out of the kinetic energy at once.
void LongitudinalPlant::book_discrete(double energy_before_j) {
  if (layout_->energy >= 0) y_[static_cast<std::size_t>(layout_->energy) + kEnergyTerms - 1] += kinetic_energy_j() - energy_before_j;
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
  const double hold = e.rolling_n + e.trailer_rolling_n + e.brake_n + e.trailer_brake_n + e.retarder_n;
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
    const int gear = mode_.gear;
    const double ratio = driveline_.overall_ratio(gear);
    const double j1 = ((mode_.clutch == ClutchState::kLocked ? driveline_.prime_mover().inertia_kgm2() : 0.0) +
                       params_.driveline.gearbox.inertia_kgm2) * ratio * ratio * driveline_.efficiency(gear);
    const double j2 = m * r * r + wheel_inertia_kgm2_;
    const double inverse = 1.0 / j1 + 1.0 / j2;
    const ShaftParams& shaft = params_.driveline.shafts;
    rate = std::max(rate, mode_step_rate(shaft.stiffness_nm_per_rad * inverse, shaft.damping_nms_per_rad * inverse));
  }
  if (layout_->trailer_dynamic()) {
    const TrailerParams& t = *params_.trailer;
    const double inverse = 1.0 / m + 1.0 / t.mass_kg;
    rate = std::max(rate, mode_step_rate(t.coupling_stiffness_n_per_m * inverse, t.coupling_damping_ns_per_m * inverse));
  }
  if (layout_->lag >= 0) rate = std::max(rate, 1.0 / driveline_.prime_mover().torque_lag_s());
  if (layout_->slip >= 0) rate = std::max(rate, std::max(y_[Layout::kV], 0.0) / running_gear_->relaxation_length_m());
  return rate > 0.0 ? std::min(options_.max_step_s, kMaxStepPhase / rate) : options_.max_step_s;
}

void LongitudinalPlant::advance(const Controls& controls, double t_end_s) {
  // RK4 starts afresh at every tick and after every event: a jump of the controls or of the
  // discrete state is taken exactly, with no history to restart.
  Gearbox& gearbox = driveline_.gearbox();
  controls_ = controls;
  gearbox.request(controls.gear_request, t_);
  while (t_ < t_end_s) {
    gearbox.update(t_);
    change_mode(Mode{gearbox.engaged(), select_clutch_state(y_.data(), gearbox.engaged())});
    accessory_nm_ = driveline_.accessories().torque_nm(t_);
    double t_stop = std::min(t_end_s, driveline_.accessories().next_change_s(t_));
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
    if (layout_->slip >= 0 && params_.body.cg_height_m > 0.0) last_accel_mps2_ = evaluate(y_.data(), nullptr).accel;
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
  s.mass_kg = params_.total_mass_kg();
  s.grade_rad = e.grade_rad;
  s.engine_speed_radps = e.pm_speed;
  s.engine_torque_nm = e.pm_torque;
  s.engine_friction_torque_nm = driveline_.prime_mover().internal_loss_torque_nm(e.pm_speed, e.pm_torque);
  s.shaft_torque_nm = e.wheel_torque;
  s.accessory_torque_nm = accessory_nm_;
  s.retarder_force_n = e.retarder_n;
  s.regen_force_n = e.regen_n;
  s.friction_brake_force_n = e.brake_n + e.trailer_brake_n;
  s.coupling_force_n = e.coupling_n;
  s.accelerator_pedal = controls_.accelerator_pedal;
  s.brake_demand = controls_.brake_demand;
  s.gear = driveline_.gearbox().engaged();
  // The pedal is what CCVS1 reports: pressed by the driver, or held half down through a launch.
  const bool pedal_clutch = params_.driveline.clutch && params_.driveline.clutch->pedal_operated;
  s.clutch_depressed = pedal_clutch && (controls_.clutch_depressed || mode_.clutch == ClutchState::kSlipping);
  s.driveline_engaged = mode_.clutch == ClutchState::kLocked && s.gear > 0;
  s.brake_applied = controls_.brake_demand > 0.0;
  return s;
}

WheelForceRange LongitudinalPlant::wheel_force_range() const {
  // The pull at either end of the pedal in the state as it stands, lag and compliance aside.
  const int gear = mode_.gear;
  if (!mode_.connected() && !(gear > 0 && params_.driveline.clutch && !controls_.clutch_depressed)) return {};
  const PrimeMover& mover = driveline_.prime_mover();
  const double r = radius_m_;
  const double input = input_speed_radps(y_.data(), mode_.connected() ? mode_ : Mode{gear, ClutchState::kOpen});
  const double speed = mode_.clutch == ClutchState::kSlipping || (params_.driveline.clutch && mode_.clutch == ClutchState::kOpen)
                           ? std::max(input, params_.driveline.clutch ? params_.driveline.clutch->launch_speed_radps : 0.0)
                           : input;
  const double coast_nm = params_.driveline.regen
                              ? std::min(params_.driveline.regen->coast_torque_nm, mover.regen_capacity_nm(speed)) *
                                    driveline_.regen_share(y_[Layout::kV])
                              : 0.0;
  const double up = mover.shaft_torque_nm(speed, 0.0) - coast_nm - accessory_nm_;
  const double down = mover.shaft_torque_nm(speed, 1.0) - accessory_nm_;
  const bool slipping_launch = speed > input;  // a slipping clutch passes no negative torque
  return {driveline_.wheel_torque_nm(slipping_launch ? std::max(up, 0.0) : up, gear) / r,
          driveline_.wheel_torque_nm(down, gear) / r};
}

std::unique_ptr<Plant> make_plant(const VehicleParams& params, const Road& road, const PlantOptions& options) {
  return std::make_unique<LongitudinalPlant>(params, road, options);
}

}  // namespace wb
