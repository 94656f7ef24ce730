#include "estimators/rls_f.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "estimators/estimator_registry.hpp"

namespace wb {
namespace {

constexpr double kGapPeriods = 2.5;  // a wheel-speed gap longer than this many periods restarts the chain
constexpr double kMaxPendingS = 60.0;  // longest a sample waits for a GNSS chord to confirm it [s]

void check(bool ok, const char* key, double value, const char* range) {
  require_input(ok, std::string("rls_f: ") + key + " = " + std::to_string(value) + " is outside " + range);
}


// The angle a − b wrapped to (−π, π] [rad].
double angle_difference(double a, double b) { return std::remainder(a - b, 2.0 * kPi); }

// The registry entry: parameters by name, with the defaults of RlsFOptions, in scenario units.
std::vector<ParameterSpec> rls_f_parameters() {
  const RlsFOptions d;  // the defaults, in SI
  using P = ParameterSpec;
  using F = SpeedFusionFilter;
  return {
      P::number("lambda", d.lambda, 0.9, 1.0, "RLS forgetting factor per 10 Hz update [-] ([Jia 2023] §2: 0.98)"),
      P::number("initial_coeff", d.initial_coeff, 0.0, 0.3, "start f [-]; 0 = the nominal vehicle's coefficient"),
      P::number("p0", d.p0, 1e-6, 1e6,
                "initial normalised covariance of f [-]: prior variance of f over the per-sample error variance in f"),
      P::number("max_coeff", d.max_coeff, 0.01, 1.0, "f is projected onto [0, max_coeff] [-]"),
      P::number("mass_kg", d.mass_kg, 0.0, 2.0e5, "the mass the method takes as known [kg]; 0 = the nominal unladen mass"),
      P::number("grade_deg", d.grade_rad / kDegToRad, -25.0, 25.0,
                "the road grade the method takes as known, positive uphill [deg] (no bus carries a pitch)"),
      P::number("max_pitch_deg", d.max_pitch_rad / kDegToRad, 0.1, 45.0, "slope rule alpha_th [deg] ([Jia 2023] §3: 3)"),
      P::number("max_accel_mps2", d.max_accel_mps2, 0.01, 5.0, "acceleration rule a_th [m/s²] ([Jia 2023] §3: 0.4)"),
      P::number("settle_s", d.settle_s, 0.0, 120.0,
                "the screened data must span more than this before f is estimated, t_s [s] ([Jia 2023] §3: 10)"),
      P::number("max_heading_change_deg", d.max_heading_change_rad / kDegToRad, 0.1, 180.0,
                "straight-driving rule gamma_th: heading change since the stretch began [deg] ([Jia 2023] §3: 5)"),
      P::number("heading_chord_m", d.heading_chord_m, 1.0, 1000.0, "shortest GNSS chord a heading is taken from [m]"),
      P::number("min_speed_kmh", d.min_speed_mps / kKmhToMps, 0.0, 100.0, "no sample below this speed [km/h]"),
      P::number("speed_period_s", d.speed_period_s, 0.005, 1.0,
                "nominal wheel-speed frame period [s] (CCVS1: 0.1); a gap over 2.5 of them restarts the filter"),
      P::integer("min_updates", d.min_updates, 0, 1000000, "RLS updates before f is valid [-]"),
      P::number("kf_q_position_m2", d.filter.q(F::kPosition), 0.0, 100.0, "speed fusion filter: Q of p per step [m²]"),
      P::number("kf_q_speed_m2ps2", d.filter.q(F::kSpeed), 0.0, 100.0, "speed fusion filter: Q of v per step [(m/s)²]"),
      P::number("kf_q_accel_m2ps4", d.filter.q(F::kAccel), 0.0, 100.0,
                "speed fusion filter: Q of a per step [(m/s²)²] ([Jia 2023] §3: 0.5, as read)"),
      P::number("kf_q_accel_random_walk_m2ps4", d.filter.q_accel_random_walk, 0.0, 100.0,
                "speed fusion filter without an accelerometer: Q of the random-walk a per step [(m/s²)²] (derived)"),
      P::number("kf_r_position_m2", d.filter.r(F::kPosition), 1e-6, 100.0, "speed fusion filter: R of p [m²] ([Jia 2023]: 0.2)"),
      P::number("kf_r_speed_m2ps2", d.filter.r(F::kSpeed), 1e-6, 100.0,
                "speed fusion filter: R of a speed [(m/s)²] ([Jia 2023]: 0.2)"),
      P::number("kf_r_accel_m2ps4", d.filter.r(F::kAccel), 1e-6, 100.0,
                "speed fusion filter: R of the differenced speed [(m/s²)²] ([Jia 2023]: 0.2)"),
      P::number("kf_p0", d.filter.p0(F::kAccel), 1e-6, 100.0,
                "speed fusion filter: initial P of each state [SI²] ([Jia 2023]: 0.1)"),
  };
}

std::unique_ptr<Estimator> make_rls_f(const EstimatorContext& c) {
  const EstimatorParameters& p = c.parameters;
  using F = SpeedFusionFilter;
  RlsFOptions o;
  o.lambda = p.number("lambda");
  o.initial_coeff = p.number("initial_coeff");
  o.p0 = p.number("p0");
  o.max_coeff = p.number("max_coeff");
  o.mass_kg = p.number("mass_kg");
  o.grade_rad = p.number("grade_deg") * kDegToRad;
  o.max_pitch_rad = p.number("max_pitch_deg") * kDegToRad;
  o.max_accel_mps2 = p.number("max_accel_mps2");
  o.settle_s = p.number("settle_s");
  o.max_heading_change_rad = p.number("max_heading_change_deg") * kDegToRad;
  o.heading_chord_m = p.number("heading_chord_m");
  o.min_speed_mps = p.number("min_speed_kmh") * kKmhToMps;
  o.speed_period_s = p.number("speed_period_s");
  o.min_updates = static_cast<std::uint32_t>(p.integer("min_updates"));
  o.filter.q = F::Vector(p.number("kf_q_position_m2"), p.number("kf_q_speed_m2ps2"), p.number("kf_q_accel_m2ps4"));
  o.filter.r = F::Vector(p.number("kf_r_position_m2"), p.number("kf_r_speed_m2ps2"), p.number("kf_r_accel_m2ps4"));
  o.filter.p0 = F::Vector::Constant(p.number("kf_p0"));
  o.filter.q_accel_random_walk = p.number("kf_q_accel_random_walk_m2ps4");
  return std::make_unique<RlsF>(c.name, c.vehicle, c.signals, o);
}

const EstimatorRegistration kRegistration{EstimatorInfo{
    "rls_f",
    "rolling-resistance coefficient of a tracked vehicle by RLS (lambda 0.98) on screened steady straight "
    "stretches, acceleration from a 3-state Kalman filter (Jia et al. 2023, Sensors 23:7549)",
    {{bus_signal::kWheelSpeed}, {bus_signal::kActualEngineTorque}, {bus_signal::kCurrentGear}},
    rls_f_parameters(),
    make_rls_f}};

}  // namespace

void RlsFOptions::validate() const {
  check(std::isfinite(lambda) && lambda > 0.0 && lambda <= 1.0, "lambda", lambda, "(0, 1]");
  check(std::isfinite(max_coeff) && max_coeff > 0.0 && max_coeff <= 1.0, "max_coeff", max_coeff, "(0, 1]");
  check(std::isfinite(initial_coeff) && initial_coeff >= 0.0 && initial_coeff <= max_coeff, "initial_coeff",
        initial_coeff, "[0, max_coeff]");
  check(std::isfinite(p0) && p0 > 0.0, "p0", p0, "(0, inf)");
  check(std::isfinite(mass_kg) && mass_kg >= 0.0, "mass_kg", mass_kg, "[0, inf)");
  check(std::isfinite(grade_rad) && std::abs(grade_rad) <= 0.5, "grade_rad", grade_rad, "[-0.5, 0.5]");
  check(std::isfinite(max_pitch_rad) && max_pitch_rad > 0.0 && max_pitch_rad < 0.5 * kPi, "max_pitch_rad",
        max_pitch_rad, "(0, pi/2)");
  check(std::isfinite(max_accel_mps2) && max_accel_mps2 > 0.0, "max_accel_mps2", max_accel_mps2, "(0, inf)");
  check(std::isfinite(settle_s) && settle_s >= 0.0, "settle_s", settle_s, "[0, inf)");
  check(std::isfinite(max_heading_change_rad) && max_heading_change_rad > 0.0 && max_heading_change_rad <= kPi,
        "max_heading_change_rad", max_heading_change_rad, "(0, pi]");
  check(std::isfinite(heading_chord_m) && heading_chord_m > 0.0, "heading_chord_m", heading_chord_m, "(0, inf)");
  check(std::isfinite(min_speed_mps) && min_speed_mps >= 0.0, "min_speed_mps", min_speed_mps, "[0, inf)");
  check(std::isfinite(speed_period_s) && speed_period_s > 0.0, "speed_period_s", speed_period_s, "(0, inf)");
  filter.validate();
}

RlsF::Rls::Options RlsF::rls_options(const RlsFOptions& o) {
  o.validate();
  Rls::Options r;
  r.lambda(0) = o.lambda;
  r.p0(0) = o.p0;
  r.theta_min(0) = 0.0;
  r.theta_max(0) = o.max_coeff;
  r.validate();
  return r;
}

RlsF::RlsF(std::string name, const NominalVehicle& vehicle, const SignalSet& signals, const RlsFOptions& options)
    : name_(std::move(name)),
      options_(options),
      vehicle_((vehicle.validate(), vehicle)),
      air_coeff_(0.5 * vehicle.air_density_kgpm3 * vehicle.drag_area_m2),
      weight_n_(0.0),
      reference_torque_nm_(vehicle.reference_torque_nm > 0.0 ? vehicle.reference_torque_nm : std::nan("")),
      speed_(signals.require(bus_signal::kWheelSpeed)),
      torque_(signals.require(bus_signal::kActualEngineTorque)),
      friction_(signals.find(bus_signal::kNominalFrictionTorque)),
      reference_(signals.find(bus_signal::kEngineReferenceTorque)),
      gear_(signals.require(bus_signal::kCurrentGear)),
      clutch_(signals.find(bus_signal::kClutchSwitch)),
      brake_(signals.find(bus_signal::kBrakeSwitch)),
      engaged_(signals.find(bus_signal::kDrivelineEngaged)),
      gnss_speed_(signals.find(bus_signal::kGnssSpeed)),
      latitude_(signals.find(bus_signal::kGnssLatitude)),
      longitude_(signals.find(bus_signal::kGnssLongitude)),
      accel_(signals.find(bus_signal::kLongitudinalAccel)),
      heading_on_bus_(latitude_ != SignalSet::kAbsent && longitude_ != SignalSet::kAbsent),
      filter_(options.filter),
      rls_(rls_options(options), Rls::Vector::Zero()) {
  require_input(vehicle.reference_torque_nm > 0.0 || reference_ != SignalSet::kAbsent,
                "rls_f: the bus reports the torque in percent of the reference torque, and neither the bus "
                "(engine_reference_torque) nor the vehicle (reference_torque_nm) has one");
  require_input(vehicle.gear_count() >= 1, "rls_f: the vehicle has no forward gear");
  if (options_.mass_kg == 0.0) options_.mass_kg = vehicle.unladen_mass_kg;
  if (options_.initial_coeff == 0.0) options_.initial_coeff = std::min(vehicle.rolling_resistance_coeff, options_.max_coeff);
  weight_n_ = options_.mass_kg * kGravity;
  require_input(weight_n_ > 0.0, "rls_f: the vehicle's unladen mass must be > 0");
  // A switch the bus does not carry cannot be pressed.
  if (clutch_ == SignalSet::kAbsent) clutch_pressed_ = false;
  if (brake_ == SignalSet::kAbsent) brake_pressed_ = false;
  if (engaged_ == SignalSet::kAbsent) disengaged_ = false;
  rls_.reset(Rls::Vector::Constant(options_.initial_coeff));
  estimate_.rolling_resistance_coeff.value = rls_.theta()(0);
  estimate_.rolling_resistance_coeff.valid = false;
  diagnostics_.heading_rad = std::nan("");
}

int RlsF::valid_gear(double value) const {
  if (!std::isfinite(value)) return 0;
  const double r = std::round(value);
  if (std::abs(value - r) > 1e-6 || r < 1.0 || r > static_cast<double>(vehicle_.gear_count())) return 0;
  return static_cast<int>(r);
}

void RlsF::update(double t_s, const SignalSnapshot& signals) {
  read_discrete(signals);
  read_torque(signals);
  read_gnss(signals);
  const SignalValue& speed = signals.get(speed_);
  if (speed.count == n_speed_) return;
  n_speed_ = speed.count;
  on_wheel_speed(t_s, speed.value, signals);
}

void RlsF::read_discrete(const SignalSnapshot& signals) {
  const SignalValue& gear = signals.get(gear_);
  if (gear.count != n_gear_) {
    n_gear_ = gear.count;
    if (!(gear.value == gear_value_)) gear_changed_ = true;  // NaN compares unequal: counts as a change
    gear_value_ = gear.value;
  }
  // NaN (not available) counts as pressed / disengaged: the state is unknown.
  const SignalValue& clutch = signals.get(clutch_);
  if (clutch_ != SignalSet::kAbsent && clutch.count != n_clutch_) {
    n_clutch_ = clutch.count;
    clutch_pressed_ = !(clutch.value == 0.0);
  }
  const SignalValue& brake = signals.get(brake_);
  if (brake_ != SignalSet::kAbsent && brake.count != n_brake_) {
    n_brake_ = brake.count;
    brake_pressed_ = !(brake.value == 0.0);
  }
  const SignalValue& engaged = signals.get(engaged_);
  if (engaged_ != SignalSet::kAbsent && engaged.count != n_engaged_) {
    n_engaged_ = engaged.count;
    disengaged_ = !(engaged.value == 1.0);
  }
  if (clutch_pressed_ || brake_pressed_ || disengaged_) pressed_in_interval_ = true;
  const SignalValue& reference = signals.get(reference_);
  if (reference_ != SignalSet::kAbsent && reference.count != n_reference_) {
    n_reference_ = reference.count;
    if (std::isfinite(reference.value) && reference.value > 0.0) reference_torque_nm_ = reference.value;
  }
}

void RlsF::read_torque(const SignalSnapshot& signals) {
  const SignalValue& torque = signals.get(torque_);
  if (torque.count == n_torque_) return;
  n_torque_ = torque.count;
  // A bus without SPN 514 reports no friction: taken as zero. Friction (250 ms) is used as last received.
  const double friction = friction_ == SignalSet::kAbsent ? 0.0 : signals.value(friction_);
  const double net_nm = (torque.value - friction) * reference_torque_nm_;
  if (!std::isfinite(net_nm)) {
    torque_clean_ = false;
    return;
  }
  torque_sum_nm_ += net_nm;
  ++torque_frames_;
}

void RlsF::read_gnss(const SignalSnapshot& signals) {
  const SignalValue& gnss_speed = signals.get(gnss_speed_);
  if (gnss_speed_ != SignalSet::kAbsent && gnss_speed.count != n_gnss_speed_) {
    n_gnss_speed_ = gnss_speed.count;
    gnss_speed_mps_ = gnss_speed.value;
    gnss_speed_pending_ = std::isfinite(gnss_speed.value);
  }
  if (latitude_ == SignalSet::kAbsent || longitude_ == SignalSet::kAbsent) return;
  const SignalValue& latitude = signals.get(latitude_);
  if (latitude.count == n_latitude_) return;
  n_latitude_ = latitude.count;
  const double lat = latitude.value;
  const double lon = signals.value(longitude_);  // the same VP frame carries both
  if (!std::isfinite(lat) || !std::isfinite(lon)) return;
  if (!have_anchor_) {
    anchor_lat_deg_ = lat;
    anchor_lon_deg_ = lon;
    have_anchor_ = true;
    return;
  }
  // Local north/east displacement from the anchor fix (flat earth over a chord of metres).
  const double north_m = (lat - anchor_lat_deg_) * kDegToRad * kEarthRadiusM;
  const double east_m = (lon - anchor_lon_deg_) * kDegToRad * kEarthRadiusM * std::cos(anchor_lat_deg_ * kDegToRad);
  if (std::hypot(north_m, east_m) < options_.heading_chord_m) return;
  heading_rad_ = std::atan2(east_m, north_m);
  diagnostics_.heading_rad = heading_rad_;
  anchor_lat_deg_ = lat;
  anchor_lon_deg_ = lon;
  on_heading_chord();
}

void RlsF::on_heading_chord() {
  // The chord covers every pending sample (they came after the chord's first fix, or after the
  // stretch began): it confirms them or throws the stretch away.
  if (!have_reference_heading_) {
    reference_heading_rad_ = heading_rad_;  // the stretch's heading ψ_0
    have_reference_heading_ = true;
  } else if (std::abs(angle_difference(heading_rad_, reference_heading_rad_)) > options_.max_heading_change_rad) {
    ++diagnostics_.heading_rejections;
    empty_container();
    return;
  }
  for (const Sample& s : pending_) commit(s);
  pending_.clear();
}

void RlsF::empty_container() {
  container_.clear();
  pending_.clear();
  stretch_active_ = false;
  have_reference_heading_ = false;
}

void RlsF::restart_chain() {
  have_speed_ = false;
  filter_.clear();
  empty_container();
}

void RlsF::feed(const Sample& s) {
  if (observer_) observer_(s);
  Rls::Vector h;
  h(0) = s.h;
  const Rls::UpdateResult result = rls_.update(h, s.y);
  if (std::isnan(result.error)) return;  // rejected (cannot happen: only finite samples are fed)
  ++diagnostics_.updates;
  estimate_.rolling_resistance_coeff.value = rls_.theta()(0);
  // P is the covariance only up to the unknown equation-error variance: no variance is reported.
  estimate_.rolling_resistance_coeff.valid = diagnostics_.updates >= options_.min_updates;
}

void RlsF::on_wheel_speed(double t_s, double v, const SignalSnapshot& signals) {
  ++diagnostics_.samples;
  const double v_prev = speed_mps_;
  const double dt = t_s - speed_t_s_;
  const bool chain_ok = have_speed_ && std::isfinite(v) && dt > 0.0 && dt <= kGapPeriods * options_.speed_period_s;
  // The interval that just ended, before the next one starts.
  const bool interval_clean = torque_clean_ && torque_frames_ > 0 && !gear_changed_ && !pressed_in_interval_;
  const double torque_nm = torque_frames_ > 0 ? torque_sum_nm_ / torque_frames_ : std::nan("");
  torque_sum_nm_ = 0.0;
  torque_frames_ = 0;
  torque_clean_ = true;
  gear_changed_ = false;
  pressed_in_interval_ = clutch_pressed_ || brake_pressed_ || disengaged_;

  if (!std::isfinite(v)) {
    restart_chain();
    return;
  }
  if (!chain_ok) {
    if (have_speed_) ++diagnostics_.filter_restarts;
    empty_container();
    filter_.reset(v, 0.0);
    have_speed_ = true;
    speed_t_s_ = t_s;
    speed_mps_ = v;
    return;
  }
  speed_t_s_ = t_s;
  speed_mps_ = v;

  // The speed fusion filter: the accelerometer (specific force less the told grade's g·sin α) as
  // its input when the bus carries one, the wheel speed and its difference quotient, the GNSS speed.
  const double sin_a = std::sin(options_.grade_rad);
  if (accel_ != SignalSet::kAbsent) {
    filter_.predict(dt, signals.value(accel_) - kGravity * sin_a);
  } else {
    filter_.predict(dt);
  }
  filter_.update_speed(v);
  filter_.update_accel((v - v_prev) / dt);
  if (gnss_speed_pending_) filter_.update_speed(gnss_speed_mps_);
  gnss_speed_pending_ = false;
  const double a = filter_.accel();
  diagnostics_.accel_mps2 = a;

  const int gear = valid_gear(gear_value_);
  const bool screened = interval_clean && gear >= 1 && std::isfinite(torque_nm) && std::isfinite(a) &&
                        std::min(v, v_prev) >= options_.min_speed_mps && std::abs(a) <= options_.max_accel_mps2 &&
                        std::abs(options_.grade_rad) <= options_.max_pitch_rad;
  if (!screened) {
    empty_container();
    return;
  }
  ++diagnostics_.screened_samples;

  // y and h of eq. 3 over m·g (see the header).
  const double ratio = vehicle_.overall_ratio(gear);
  const double efficiency = vehicle_.driveline_efficiency(gear);
  const double tractive_n = torque_nm >= 0.0 ? torque_nm * ratio * efficiency / vehicle_.wheel_radius_m
                                             : torque_nm * ratio / (efficiency * vehicle_.wheel_radius_m);
  const double aero_n = air_coeff_ * (v_prev * v_prev + v_prev * v + v * v) / 3.0;
  const double inertia_n = (options_.mass_kg + vehicle_.reflected_mass_kg(gear)) * a;
  Sample s;
  s.t_s = t_s;
  s.gear = gear;
  s.torque_nm = torque_nm;
  s.resistance_n = aero_n + weight_n_ * sin_a + inertia_n;
  s.y = (tractive_n - s.resistance_n) / weight_n_;
  s.h = std::cos(options_.grade_rad);
  diagnostics_.instant_coeff = s.y / s.h;

  if (!heading_on_bus_) {
    commit(s);
    return;
  }
  // With GNSS position on the bus a sample waits for the chord that covers it. One that no chord
  // confirms within kMaxPendingS (an outage, a crawl) goes in unchecked, as without GNSS.
  pending_.push_back(s);
  while (!pending_.empty() && t_s - pending_.front().t_s > kMaxPendingS) {
    commit(pending_.front());
    pending_.pop_front();
  }
}

void RlsF::commit(const Sample& s) {
  if (stretch_active_) {
    feed(s);
    return;
  }
  container_.push_back(s);
  if (s.t_s - container_.front().t_s <= options_.settle_s) return;
  // The container spans more than t_s: the stretch qualifies, its buffered samples go in first.
  stretch_active_ = true;
  ++diagnostics_.stretches;
  for (const Sample& buffered : container_) feed(buffered);
  container_.clear();
}

}  // namespace wb
