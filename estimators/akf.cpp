#include "estimators/akf.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "core/error.hpp"
#include "core/units.hpp"
#include "estimators/estimator_registry.hpp"

namespace wb {
namespace {

// How old a resampled value may be. The fast signals come at 50-100 Hz (EEC1, ETC1): five
// periods of EEC1 is a gap, not a dropped frame. The slow ones at 4-10 Hz (EEC3, CCVS1, ETC2): twice
// EEC3's period.
constexpr double kFastAgeS = 0.1;
constexpr double kSlowAgeS = 0.5;
// Eq. 6.1 is linear in a_g; beyond these factors the linearisation says nothing (an 8 % grade with
// c = 2.5 s²/m would make the mass negative): the factor is clamped to them.
constexpr double kMinSlopeFactor = 0.5;
constexpr double kMaxSlopeFactor = 2.0;
// The radius filter's estimate is used only within the band of true radii a scenario may have.
constexpr double kRadiusBand = 0.2;

void check(bool ok, const char* key, double value, const char* range) {
  require_input(ok, std::string("akf: ") + key + " = " + std::to_string(value) + " is outside " + range);
}


KalmanFilter<1>::Matrix scalar(double x) { return KalmanFilter<1>::Matrix::Constant(x); }

}  // namespace

void AkfOptions::validate() const {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  const auto non_negative = [](double x) { return std::isfinite(x) && x >= 0.0; };
  check(positive(sample_period_s) && sample_period_s <= 0.1, "sample_period_s", sample_period_s, "(0, 0.1]");
  check(positive(initial_mass_kg), "initial_mass_kg", initial_mass_kg, "(0, inf)");
  check(positive(p0_mass_kg2), "p0_mass_kg2", p0_mass_kg2, "(0, inf)");
  check(non_negative(process_noise_kg2), "process_noise_kg2", process_noise_kg2, "[0, inf)");
  check(positive(measurement_noise_n2), "measurement_noise_n2", measurement_noise_n2, "(0, inf)");
  check(positive(lowpass_alpha) && lowpass_alpha <= 1.0, "lowpass_alpha", lowpass_alpha, "(0, 1]");
  check(non_negative(min_speed_mps), "min_speed_mps", min_speed_mps, "[0, inf)");
  check(positive(max_clutch_slip), "max_clutch_slip", max_clutch_slip, "(0, inf)");
  check(positive(max_wheel_slip), "max_wheel_slip", max_wheel_slip, "(0, inf)");
  check(non_negative(settle_s), "settle_s", settle_s, "[0, inf)");
  check(std::isfinite(slope_constant_s2pm), "slope_constant_s2pm", slope_constant_s2pm, "(-inf, inf)");
  check(non_negative(slope_max_gap_s), "slope_max_gap_s", slope_max_gap_s, "[0, inf)");
  check(non_negative(burn_in_s), "burn_in_s", burn_in_s, "[0, inf)");
  check(non_negative(min_valid_s), "min_valid_s", min_valid_s, "[0, inf)");
  check(positive(max_std_fraction), "max_std_fraction", max_std_fraction, "(0, inf)");
  check(positive(radius_p0_m2), "radius_p0_m2", radius_p0_m2, "(0, inf)");
  check(non_negative(radius_process_noise_m2), "radius_process_noise_m2", radius_process_noise_m2, "[0, inf)");
  check(positive(radius_measurement_noise_m2ps2), "radius_measurement_noise_m2ps2", radius_measurement_noise_m2ps2,
        "(0, inf)");
}

void Akf::Resampled::absorb(const SignalSnapshot& s) {
  if (index == SignalSet::kAbsent) return;
  const SignalValue& x = s.get(index);
  if (x.count == seen) return;
  seen = x.count;
  t_s = x.t_s;
  last = x.value;
  if (std::isnan(x.value)) {
    sum = std::nan("");  // a NaN frame spoils its tick: the tick's value is NaN, not a mean of the rest
  } else {
    sum += x.value;
  }
  ++n;
}

void Akf::Resampled::close_tick() {
  if (n > 0) value = sum / n;  // else hold the last tick's value
  sum = 0.0;
  n = 0;
}

Akf::Akf(std::string name, const NominalVehicle& vehicle, const SignalSet& signals, const AkfOptions& options)
    : name_(std::move(name)),
      options_((options.validate(), options)),
      vehicle_((vehicle.validate(), vehicle)),
      quantiser_(vehicle.gear_ratios),
      mass_filter_(KalmanFilter<1>::Vector::Constant(options.initial_mass_kg), scalar(options.p0_mass_kg2)),
      radius_filter_(KalmanFilter<1>::Vector::Constant(vehicle.wheel_radius_m), scalar(options.radius_p0_m2)),
      wheel_speed_(signals.require(bus_signal::kWheelSpeed, "akf")),
      reference_(signals.find(bus_signal::kEngineReferenceTorque)),
      reference_torque_nm_(vehicle.reference_torque_nm > 0.0 ? vehicle.reference_torque_nm : std::nan("")),
      radius_m_(vehicle.wheel_radius_m),
      burn_in_ticks_(static_cast<std::uint64_t>(std::llround(options.burn_in_s / options.sample_period_s))) {
  shaft_.index = signals.require(bus_signal::kOutputShaftSpeed, "akf");
  torque_.index = signals.require(bus_signal::kActualEngineTorque, "akf");
  engine_speed_.index = signals.require(bus_signal::kEngineSpeed, "akf");
  brake_.index = signals.require(bus_signal::kBrakeSwitch, "akf");
  friction_.index = signals.find(bus_signal::kNominalFrictionTorque);
  engaged_.index = signals.find(bus_signal::kDrivelineEngaged);
  clutch_.index = signals.find(bus_signal::kClutchSwitch);
  gear_.index = signals.find(bus_signal::kCurrentGear);
  front_axle_.index = signals.find(bus_signal::kFrontAxleSpeed);
  rear_left_.index = signals.find(bus_signal::kRearLeftWheelRelativeSpeed);
  rear_right_.index = signals.find(bus_signal::kRearRightWheelRelativeSpeed);
  require_input(engaged_.index != SignalSet::kAbsent || clutch_.index != SignalSet::kAbsent,
                "akf needs the signal driveline_engaged [1] or clutch_switch [1] (whether torque reaches the "
                "wheels), and the bus carries neither");
  require_input(vehicle.reference_torque_nm > 0.0 || reference_ != SignalSet::kAbsent,
                "akf: the bus reports the torque in percent of the reference torque, and neither the bus "
                "(engine_reference_torque) nor the vehicle (reference_torque_nm) has one");
  speed_lp_.alpha = force_lp_.alpha = options_.lowpass_alpha;
  diagnostics_.filter_mass_kg = options_.initial_mass_kg;
  diagnostics_.filter_variance_kg2 = options_.p0_mass_kg2;
  diagnostics_.wheel_radius_m = vehicle.wheel_radius_m;
  diagnostics_.uncompensated_mean_kg = std::nan("");
  refresh_estimate();
}

std::vector<Akf::Resampled*> Akf::resampled() {
  return {&shaft_, &torque_, &engine_speed_, &friction_, &brake_, &engaged_, &clutch_, &gear_, &front_axle_,
          &rear_left_, &rear_right_};
}

void Akf::update(double t_s, const SignalSnapshot& signals) {
  if (!std::isfinite(t_s)) return;
  if (std::isnan(next_tick_s_)) next_tick_s_ = t_s + options_.sample_period_s;
  // The frame at t_s is already in the snapshot: the ticks before it run on the frames before it.
  while (next_tick_s_ < t_s) {
    tick(next_tick_s_);
    next_tick_s_ += options_.sample_period_s;
  }
  const SignalValue& reference = signals.get(reference_);
  if (std::isfinite(reference.value) && reference.value > 0.0) reference_torque_nm_ = reference.value;
  for (Resampled* r : resampled()) r->absorb(signals);
  const SignalValue& wheel_speed = signals.get(wheel_speed_);
  if (wheel_speed.count != n_wheel_speed_) {
    n_wheel_speed_ = wheel_speed.count;
    update_radius(wheel_speed);
  }
}

void Akf::update_radius(const SignalValue& wheel_speed) {
  // v = r·ω_w (eq. 5.1), ω_w = ω_p/i_0 from the shaft's latest frame, if it is no older than one
  // CCVS1 latency apart (10 ms at 100 Hz) would make it
  const double v = wheel_speed.value;
  const double omega_w = shaft_.last / vehicle_.final_drive_ratio;
  if (!std::isfinite(v) || !std::isfinite(omega_w) || v < options_.min_speed_mps || omega_w <= 0.0 ||
      std::abs(wheel_speed.t_s - shaft_.t_s) > kFastAgeS) {
    return;
  }
  radius_filter_.predict(scalar(1.0), scalar(options_.radius_process_noise_m2));
  const auto result = radius_filter_.update<1>(Eigen::Matrix<double, 1, 1>::Constant(v),
                                               Eigen::Matrix<double, 1, 1>::Constant(omega_w),
                                               scalar(options_.radius_measurement_noise_m2ps2));
  if (result.applied) ++diagnostics_.radius_updates;
  const double r = radius_filter_.x()(0);
  const double nominal = vehicle_.wheel_radius_m;
  if (std::isfinite(r) && std::abs(r - nominal) <= kRadiusBand * nominal) radius_m_ = r;
  diagnostics_.wheel_radius_m = radius_m_;
}

int Akf::gear_at(double t_s) {
  if (gear_.index != SignalSet::kAbsent && gear_.fresh(t_s, kSlowAgeS)) {
    // SPN 523: the gear engaged (a mean over a tick with a change is no whole number: none)
    const double g = gear_.value;
    const double r = std::round(g);
    if (std::abs(g - r) <= 1e-9 && r >= 1.0 && r <= vehicle_.gear_count()) return static_cast<int>(r);
  }
  // No gear signal, or none valid: ETC2 comes at 10 Hz, so after a shift it may still say neutral
  // while ETC1 (100 Hz) already says engaged. The quantiser of ω_e/ω_p knows at once (§5.2).
  if (gear_.index != SignalSet::kAbsent && !(engaged_.index != SignalSet::kAbsent && engaged_.value == 1.0)) return 0;
  ++diagnostics_.quantised_gears;
  return quantiser_.quantise(engine_speed_.value / shaft_.value);
}

bool Akf::engaged_at(double t_s, int gear) const {
  if (gear <= 0) return false;
  if (engaged_.index != SignalSet::kAbsent) return engaged_.fresh(t_s, kSlowAgeS) && engaged_.value == 1.0;
  return clutch_.fresh(t_s, kSlowAgeS) && clutch_.value == 0.0;
}

bool Akf::wheel_slipping(double t_s) const {
  // slip = (rear − front)/front: the driven rear wheels' speed relative to the free front axle (§6.1)
  if (front_axle_.index == SignalSet::kAbsent || rear_left_.index == SignalSet::kAbsent ||
      rear_right_.index == SignalSet::kAbsent) {
    return false;
  }
  if (!front_axle_.fresh(t_s, kSlowAgeS) || !rear_left_.fresh(t_s, kSlowAgeS) || !rear_right_.fresh(t_s, kSlowAgeS)) {
    return false;  // not known: an optional signal, not a reason to stop
  }
  const double front = front_axle_.value;
  if (front < options_.min_speed_mps || front <= 0.0) return false;
  const double slip = 0.5 * (rear_left_.value + rear_right_.value) / front;
  return std::abs(slip) > options_.max_wheel_slip;
}

void Akf::tick(double t_s) {
  for (Resampled* r : resampled()) r->close_tick();
  ++diagnostics_.ticks;
  const bool data_ok = shaft_.fresh(t_s, kFastAgeS) && torque_.fresh(t_s, kFastAgeS) &&
                       engine_speed_.fresh(t_s, kFastAgeS) && std::isfinite(reference_torque_nm_) &&
                       (friction_.index == SignalSet::kAbsent || friction_.fresh(t_s, kSlowAgeS));
  if (!data_ok) {
    ++diagnostics_.invalid_ticks;
    restart_filters();
    time_update(false);
    refresh_estimate();
    return;
  }
  const int gear = gear_at(t_s);
  const bool engaged = engaged_at(t_s, gear);
  const double r = radius_m_;
  const double i0 = vehicle_.final_drive_ratio;
  const double v = r * shaft_.value / i0;
  diagnostics_.speed_mps = v;

  // drive force at the wheels (eq. 4.11 corrected, 4.13), the air drag (4.15) and the inertia of the
  // rotating parts (reflected to the wheel with the estimated radius)
  double drive_n = 0.0;
  diagnostics_.lossless_drive_force_n = 0.0;
  diagnostics_.efficiency_applied = 1.0;
  diagnostics_.gear = gear;
  diagnostics_.engaged = engaged;
  // open: the wheels and, in a gear, the gearbox turn with the road (the engine is off the clutch)
  double rotating_kg = vehicle_.wheel_inertia_kgm2 / (r * r);
  if (gear > 0) {
    const double ratio = vehicle_.overall_ratio(gear);
    rotating_kg += vehicle_.gearbox_inertia_kgm2 * ratio * ratio / (r * r);
  }
  if (engaged) {
    const double friction = friction_.index == SignalSet::kAbsent ? 0.0 : friction_.value;
    const double net_nm = (torque_.value - friction) * reference_torque_nm_;
    const double ratio = vehicle_.overall_ratio(gear);
    const double eta = options_.use_driveline_efficiency ? vehicle_.driveline_efficiency(gear) : 1.0;
    diagnostics_.lossless_drive_force_n = net_nm * ratio / r;
    diagnostics_.efficiency_applied = net_nm >= 0.0 ? eta : 1.0 / eta;
    drive_n = diagnostics_.lossless_drive_force_n * diagnostics_.efficiency_applied;
    rotating_kg = ((vehicle_.prime_mover_inertia_kgm2 + vehicle_.gearbox_inertia_kgm2) * ratio * ratio +
                   vehicle_.wheel_inertia_kgm2) / (r * r);
  }
  const double air_n = 0.5 * vehicle_.air_density_kgpm3 * vehicle_.drag_area_m2 * v * v;
  if (!engaged) open_rotating_kg_ = rotating_kg;
  track_driveline(engaged, t_s, v);
  if (!have_speed_) {  // the first tick after a (re)start: no difference yet
    have_speed_ = true;
    last_speed_ = v;
    consistent_since_s_ = std::nan("");
    time_update(false);
    refresh_estimate();
    return;
  }
  const double accel_raw = (v - last_speed_) / options_.sample_period_s;  // eq. 3.1
  last_speed_ = v;
  // the same low-pass (3.4) on both sides keeps F = m·a exact for the filtered pair
  const double a = speed_lp_.step(accel_raw);
  const double force_n = force_lp_.step(drive_n - air_n - rotating_kg * accel_raw) -
                         mass_filter_.x()(0) * kGravity * vehicle_.rolling_resistance_coeff;
  diagnostics_.accel_mps2 = a;
  diagnostics_.force_n = force_n;

  // on/off thresholds (§6.1)
  const bool brake = !(brake_.fresh(t_s, kSlowAgeS) && brake_.value == 0.0);
  const double omega_e = engine_speed_.value;
  const bool clutch_slip = engaged && std::abs(omega_e - vehicle_.gear_ratios[static_cast<std::size_t>(gear - 1)] *
                                                            shaft_.value) > options_.max_clutch_slip * std::max(omega_e, 1.0);
  const bool wheel_slip = wheel_slipping(t_s);
  // Open at low speed is a launch or a creep: the clutch may slip and pass torque the model sets to 0.
  // Open above it is a shift (torque interrupted) or coasting: F_w = 0 holds.
  const bool launching = !engaged && v < options_.min_speed_mps;
  if (brake || clutch_slip || wheel_slip || launching) {
    consistent_since_s_ = std::nan("");  // the model misses a force: the filters need to forget it
  } else if (std::isnan(consistent_since_s_)) {
    consistent_since_s_ = t_s;
  }
  bool valid = false;
  if (!engaged) {
    ++diagnostics_.gated_driveline;
  } else if (brake) {
    ++diagnostics_.gated_brake;
  } else if (v < options_.min_speed_mps) {
    ++diagnostics_.gated_speed;
  } else if (clutch_slip) {
    ++diagnostics_.gated_clutch_slip;
  } else if (wheel_slip) {
    ++diagnostics_.gated_wheel_slip;
  } else if (t_s - consistent_since_s_ < options_.settle_s) {
    ++diagnostics_.gated_settling;
  } else {
    valid = true;
  }
  // a segment of hits is closed by a shift (eq. 6.1 may correct it), or uncorrected by anything else
  if (!valid && engaged) close_segment(std::nan(""));

  time_update(valid);
  if (valid) {
    // eq. 3.7-3.9: θ̂ += K·(F_tot − a·θ̂), K = P·a/(R + a·P·a)
    const KalmanUpdateResult result = mass_filter_.update<1>(Eigen::Matrix<double, 1, 1>::Constant(force_n),
                                                             Eigen::Matrix<double, 1, 1>::Constant(a),
                                                             scalar(options_.measurement_noise_n2));
    if (result.p_lost) ++diagnostics_.p_losses;
    if (result.applied) add_hit(t_s, mass_filter_.x()(0), a);
  }
  refresh_estimate();
}

void Akf::time_update(bool valid) {
  // eq. 3.5: θ(t+1) = θ(t) + w; gated off, K = 0 and P grows by Q, or is held (the thesis does not say)
  if (valid || !options_.freeze_p_when_gated) {
    mass_filter_.predict(scalar(1.0), scalar(options_.process_noise_kg2));
  }
}

void Akf::track_driveline(bool engaged, double t_s, double v) {
  // a_g is taken between the second and the last open tick: the ticks at either end hold frames
  // from before the driveline opened or after it closed, under full torque.
  if (was_engaged_ && !engaged) {  // the driveline opens: a shift begins
    open_tracked_ = v >= options_.min_speed_mps;
    open_ticks_ = 0;
    shift_braked_ = false;
  }
  if (!engaged && open_tracked_) {
    if (++open_ticks_ == 2) {
      open_start_s_ = t_s;
      open_start_speed_ = v;
    }
    open_end_s_ = t_s;
    open_end_speed_ = v;
    if (!(brake_.fresh(t_s, kSlowAgeS) && brake_.value == 0.0)) shift_braked_ = true;
  }
  if (!was_engaged_ && engaged && open_tracked_) {  // it closes again: a_g over the open interval
    open_tracked_ = false;
    const double dt = open_end_s_ - open_start_s_;
    const bool recent = open_start_s_ - last_hit_s_ <= options_.slope_max_gap_s + 2.0 * options_.sample_period_s;
    if (open_ticks_ >= 4 && recent && !shift_braked_ && segment_hits_ > 0) {
      double a_g = (open_end_speed_ - open_start_speed_) / dt;
      if (options_.slope_remove_resistance) {
        // coasting on the level decelerates by (m·g·C_r + F_air)/(m + m_rot): what is left is
        // −g·sin α·m/(m + m_rot), scaled back to −g·sin α
        const double v_mean = 0.5 * (open_end_speed_ + open_start_speed_);
        const double mass = std::max(output_mass(), 1.0);
        const double inertia = (mass + open_rotating_kg_) / mass;
        a_g = a_g * inertia + kGravity * vehicle_.rolling_resistance_coeff +
              0.5 * vehicle_.air_density_kgpm3 * vehicle_.drag_area_m2 * v_mean * v_mean / mass;
      }
      close_segment(a_g);
    } else {
      close_segment(std::nan(""));
    }
  }
  was_engaged_ = engaged;
}

void Akf::close_segment(double a_g) {
  if (segment_hits_ == 0) return;
  double factor = 1.0;
  if (std::isfinite(a_g)) {
    const double c = options_.adaptive_slope_constant
                         ? (segment_accel2_sum_ > 0.0 ? segment_accel_sum_ / segment_accel2_sum_ : 0.0)
                         : options_.slope_constant_s2pm;
    factor = std::clamp(1.0 + a_g * c, kMinSlopeFactor, kMaxSlopeFactor);  // eq. 6.1: m_c = m_e + m_e·a_g·c
    ++diagnostics_.slope_corrections;
    diagnostics_.last_slope_accel_mps2 = a_g;
  }
  closed_sum_ += factor * segment_sum_;
  closed_raw_sum_ += segment_sum_;
  segment_sum_ = segment_accel_sum_ = segment_accel2_sum_ = 0.0;
  segment_hits_ = 0;
}

void Akf::add_hit(double t_s, double theta, double a) {
  ++diagnostics_.hits;
  last_hit_s_ = t_s;
  if (diagnostics_.hits <= burn_in_ticks_) return;
  ++mean_hits_;
  ++segment_hits_;
  segment_sum_ += theta;
  segment_accel_sum_ += a;
  segment_accel2_sum_ += a * a;
}

void Akf::restart_filters() {
  speed_lp_.initialized = false;
  force_lp_.initialized = false;
  have_speed_ = false;
  consistent_since_s_ = std::nan("");
  close_segment(std::nan(""));
  open_tracked_ = false;
  was_engaged_ = false;
}

double Akf::output_mass() const {
  if (mean_hits_ == 0) return std::nan("");
  return (closed_sum_ + segment_sum_) / static_cast<double>(mean_hits_);
}

void Akf::refresh_estimate() {
  diagnostics_.filter_mass_kg = mass_filter_.x()(0);
  diagnostics_.filter_variance_kg2 = mass_filter_.p()(0, 0);
  diagnostics_.uncompensated_mean_kg =
      mean_hits_ > 0 ? (closed_raw_sum_ + segment_sum_) / static_cast<double>(mean_hits_) : std::nan("");
  const double mass = output_mass();
  // The output is a running mean of a filter state, not the state: P is not its variance, and no
  // variance is reported.
  estimate_.mass_kg.value = std::isfinite(mass) && mass > 0.0 ? mass : std::nan("");
  const double theta = mass_filter_.x()(0);
  estimate_.mass_kg.valid = std::isfinite(estimate_.mass_kg.value) &&
                            static_cast<double>(mean_hits_) * options_.sample_period_s >= options_.min_valid_s &&
                            std::sqrt(mass_filter_.p()(0, 0)) <= options_.max_std_fraction * theta;
}

namespace {

AkfOptions options_from(const EstimatorParameters& p) {
  AkfOptions o;
  o.sample_period_s = p.number("sample_period_s");
  o.initial_mass_kg = p.number("initial_mass_kg");
  o.p0_mass_kg2 = p.number("p0_mass_kg2");
  o.process_noise_kg2 = p.number("process_noise_kg2");
  o.measurement_noise_n2 = p.number("measurement_noise_n2");
  o.lowpass_alpha = p.number("lowpass_alpha");
  o.min_speed_mps = p.number("min_speed_kmh") * kKmhToMps;
  o.max_clutch_slip = p.number("max_clutch_slip");
  o.max_wheel_slip = p.number("max_wheel_slip");
  o.settle_s = p.number("settle_s");
  o.use_driveline_efficiency = p.integer("use_driveline_efficiency") != 0;
  o.freeze_p_when_gated = p.integer("freeze_p_when_gated") != 0;
  o.slope_constant_s2pm = p.number("slope_constant_s2pm");
  o.adaptive_slope_constant = p.integer("adaptive_slope_constant") != 0;
  o.slope_max_gap_s = p.number("slope_max_gap_s");
  o.slope_remove_resistance = p.integer("slope_remove_resistance") != 0;
  o.burn_in_s = p.number("burn_in_s");
  o.min_valid_s = p.number("min_valid_s");
  o.max_std_fraction = p.number("max_std_fraction");
  o.radius_p0_m2 = p.number("radius_p0_m2");
  o.radius_process_noise_m2 = p.number("radius_process_noise_m2");
  o.radius_measurement_noise_m2ps2 = p.number("radius_measurement_noise_m2ps2");
  return o;
}

std::vector<ParameterSpec> akf_parameters() {
  const AkfOptions d;
  using P = ParameterSpec;
  return {
      P::number("sample_period_s", d.sample_period_s, 0.005, 0.1, "filter period h [s]; 0.02: 50 Hz ([Eriksson 2009] §2.4)"),
      P::number("initial_mass_kg", d.initial_mass_kg, 100.0, 2e5, "θ(0) [kg]; 30 000 ([Eriksson 2009] §6.2)"),
      P::number("p0_mass_kg2", d.p0_mass_kg2, 1.0, 1e12, "P(0) of the mass filter [kg²] (derived: (15 t)²)"),
      P::number("process_noise_kg2", d.process_noise_kg2, 0.0, 1e8, "Q of the mass filter [kg² per tick] (derived: a memory of ≈ 27 s of driving)"),
      P::number("measurement_noise_n2", d.measurement_noise_n2, 1.0, 1e12, "R of the mass filter [N²] (derived: (2 kN)²)"),
      P::number("lowpass_alpha", d.lowpass_alpha, 1e-4, 1.0, "α of the first-order low-pass eq. 3.4 [-] (derived: 0.41 Hz at 50 Hz)"),
      P::number("min_speed_kmh", d.min_speed_mps / kKmhToMps, 0.0, 200.0, "no calculation below this speed [km/h] (§6.1; value derived)"),
      P::number("max_clutch_slip", d.max_clutch_slip, 1e-4, 1.0, "off above this clutch slip |ω_e − i_v·ω_p|/ω_e [-] (§6.1)"),
      P::number("max_wheel_slip", d.max_wheel_slip, 1e-4, 1.0, "off above this driven-wheel slip [-] (§6.1), when the bus carries EBC2"),
      P::number("settle_s", d.settle_s, 0.0, 60.0, "the conditions hold this long after a brake, slip or data gap [s]"),
      P::integer("use_driveline_efficiency", 0, 0, 1, "1: the nominal η_g·η_0 in the drive force; 0: none, the thesis's eq. 4.11"),
      P::integer("freeze_p_when_gated", 0, 0, 1, "1: P held while the filter is off; 0: P += Q every tick"),
      P::number("slope_constant_s2pm", d.slope_constant_s2pm, -100.0, 100.0, "c of eq. 6.1 [s²/m] (derived: 1/ā, ā = 0.4 m/s²); 0: no slope compensation"),
      P::integer("adaptive_slope_constant", 0, 0, 1, "1: c = Σa/Σa² of each segment instead of slope_constant_s2pm"),
      P::number("slope_max_gap_s", d.slope_max_gap_s, 0.0, 60.0, "eq. 6.1 only if the last hit is at most this before the shift [s]"),
      P::integer("slope_remove_resistance", 1, 0, 1, "1: take the modelled coasting deceleration out of a_g"),
      P::number("burn_in_s", d.burn_in_s, 0.0, 1e5, "valid time left out of the running mean [s]; 0: the thesis's plain mean"),
      P::number("min_valid_s", d.min_valid_s, 0.0, 1e5, "valid time in the mean before the estimate is valid [s]"),
      P::number("max_std_fraction", d.max_std_fraction, 1e-4, 10.0, "valid only while √P of the filter is at most this fraction of its mass [-]"),
      P::number("radius_p0_m2", d.radius_p0_m2, 1e-10, 1.0, "P(0) of the wheel-radius filter [m²]"),
      P::number("radius_process_noise_m2", d.radius_process_noise_m2, 0.0, 1e-2, "Q of the wheel-radius filter [m² per CCVS1 frame], low (§5.1)"),
      P::number("radius_measurement_noise_m2ps2", d.radius_measurement_noise_m2ps2, 1e-10, 1.0, "R of the wheel-radius filter [(m/s)²]"),
  };
}

const EstimatorRegistration kRegistration{EstimatorInfo{
    "akf",
    "mass by the adaptive Kalman filter F = m·a at 50 Hz with wheel-radius and gear filters, on/off "
    "thresholds and slope compensation (Eriksson 2009, KTH/Scania)",
    {{bus_signal::kOutputShaftSpeed},
     {bus_signal::kActualEngineTorque},
     {bus_signal::kEngineSpeed},
     {bus_signal::kWheelSpeed},
     {bus_signal::kBrakeSwitch},
     {bus_signal::kDrivelineEngaged, bus_signal::kClutchSwitch}},
    akf_parameters(),
    [](const EstimatorContext& c) -> std::unique_ptr<Estimator> {
      return std::make_unique<Akf>(c.name, c.vehicle, c.signals, options_from(c.parameters));
    }}};

}  // namespace

}  // namespace wb
