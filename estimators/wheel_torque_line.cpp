#include "estimators/wheel_torque_line.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/units.hpp"

namespace wb {

namespace {

constexpr double kStateMaxAgeS = 0.5;     // a discrete state (gear, switches) older than this is unknown
constexpr double kFrictionMaxAgeS = 1.0;  // SPN 514 comes every 250 ms and moves slowly: held this long
constexpr double kMaxCatchUpS = 10.0;     // a longer silence of the bus restarts the grid after it


SignalName speed_signal(WheelTorqueLine::SpeedSource source) {
  switch (source) {
    case WheelTorqueLine::SpeedSource::kOutputShaft: return bus_signal::kOutputShaftSpeed;
    case WheelTorqueLine::SpeedSource::kWheelBased: return bus_signal::kWheelSpeed;
    case WheelTorqueLine::SpeedSource::kFrontAxle: break;
  }
  return bus_signal::kFrontAxleSpeed;
}

}  // namespace

void WheelTorqueLine::Options::validate() const {
  require_input(std::isfinite(sample_period_s) && sample_period_s > 0.0,
                "wheel-torque line: sample_period_s = " + std::to_string(sample_period_s) + " must be > 0");
  require_input(std::isfinite(filter_cutoff_hz) && filter_cutoff_hz > 0.0 && filter_cutoff_hz < 0.5 / sample_period_s,
                "wheel-torque line: filter_cutoff_hz = " + std::to_string(filter_cutoff_hz) +
                    " must be in (0, 0.5/sample_period_s) (Nyquist of the grid)");
  require_input(std::isfinite(resample_lag_s) && resample_lag_s >= 0.0,
                "wheel-torque line: resample_lag_s = " + std::to_string(resample_lag_s) + " must be >= 0");
  require_input(std::isfinite(max_gap_s) && max_gap_s > sample_period_s,
                "wheel-torque line: max_gap_s = " + std::to_string(max_gap_s) + " must exceed sample_period_s");
  require_input(std::isfinite(min_speed_mps) && min_speed_mps >= 0.0,
                "wheel-torque line: min_speed_mps = " + std::to_string(min_speed_mps) + " must be >= 0");
  require_input(std::isfinite(settle_s) && settle_s >= 0.0,
                "wheel-torque line: settle_s = " + std::to_string(settle_s) + " must be >= 0");
}

std::vector<ParameterSpec> WheelTorqueLine::Options::parameter_specs(const Options& d) {
  return {
      ParameterSpec::number("sample_period_s", d.sample_period_s, 0.001, 0.1,
                            "period of the grid every signal is resampled to [s] ([Ritzen 1998] 5.1: 100 Hz)"),
      ParameterSpec::number("resample_lag_s", d.resample_lag_s, 0.0, 2.0,
                            "the grid runs at least this far behind the newest frame, so the frame after each instant is in [s]"),
      ParameterSpec::number("max_gap_s", d.max_gap_s, 0.002, 5.0,
                            "two samples of a signal farther apart than this are a hole in the data [s]"),
      ParameterSpec::number("filter_cutoff_hz", d.filter_cutoff_hz, 0.05, 50.0,
                            "cut-off of the 2nd-order Butterworth on acceleration and torque [Hz], below 0.5/sample_period_s"),
      ParameterSpec::number("min_speed_kmh", d.min_speed_mps / kKmhToMps, 0.0, 200.0, "no point is used below this speed [km/h]"),
      ParameterSpec::number("settle_s", d.settle_s, 0.0, 60.0, "no point is used this long after the filters (re)start [s]"),
      ParameterSpec::integer("speed_source", static_cast<long long>(d.speed_source), 0, 2,
                             "speed differentiated: 0 front axle (EBC2, the thesis's ABS wheels), 1 output shaft (ETC1), "
                             "2 wheel-based (CCVS1)"),
  };
}

WheelTorqueLine::Options WheelTorqueLine::Options::from_parameters(const EstimatorParameters& p) {
  Options o;
  o.sample_period_s = p.number("sample_period_s");
  o.resample_lag_s = p.number("resample_lag_s");
  o.max_gap_s = p.number("max_gap_s");
  o.filter_cutoff_hz = p.number("filter_cutoff_hz");
  o.min_speed_mps = p.number("min_speed_kmh") * kKmhToMps;
  o.settle_s = p.number("settle_s");
  o.speed_source = static_cast<SpeedSource>(p.integer("speed_source"));
  o.validate();
  return o;
}

WheelTorqueLine::WheelTorqueLine(const NominalVehicle& vehicle, const SignalSet& signals, const Options& options)
    : options_((options.validate(), options)),
      vehicle_((vehicle.validate(), vehicle)),
      air_coeff_(0.5 * vehicle.air_density_kgpm3 * vehicle.drag_area_m2),
      speed_scale_(options.speed_source == SpeedSource::kOutputShaft ? vehicle.wheel_radius_m / vehicle.final_drive_ratio
                                                                      : 1.0),
      reference_torque_nm_(vehicle.reference_torque_nm > 0.0 ? vehicle.reference_torque_nm : std::nan("")),
      speed_{signals.require(speed_signal(options.speed_source)), Resampler(options.max_gap_s)},
      torque_{signals.require(bus_signal::kActualEngineTorque), Resampler(options.max_gap_s)},
      friction_{signals.find(bus_signal::kNominalFrictionTorque), Resampler(kFrictionMaxAgeS)},
      gear_{signals.require(bus_signal::kCurrentGear), Resampler(kStateMaxAgeS)},
      engaged_{signals.find(bus_signal::kDrivelineEngaged), Resampler(kStateMaxAgeS)},
      clutch_{signals.find(bus_signal::kClutchSwitch), Resampler(kStateMaxAgeS)},
      brake_{signals.find(bus_signal::kBrakeSwitch), Resampler(kStateMaxAgeS)},
      reference_(signals.find(bus_signal::kEngineReferenceTorque)),
      x_filter_(options.filter_cutoff_hz, options.sample_period_s),
      y_filter_(options.filter_cutoff_hz, options.sample_period_s) {
  require_input(vehicle.reference_torque_nm > 0.0 || reference_ != SignalSet::kAbsent,
                "the bus reports the torque in percent of the reference torque, and neither the bus "
                "(engine_reference_torque) nor the vehicle (reference_torque_nm) has one");
  points_.reserve(64);
}

void WheelTorqueLine::read(Channel& channel, const SignalSnapshot& signals) {
  const SignalValue& s = signals.get(channel.index);
  if (s.count == channel.count) return;
  channel.count = s.count;
  channel.samples.push(s.t_s, s.value);
}

void WheelTorqueLine::update(double t_s, const SignalSnapshot& signals) {
  points_.clear();
  const SignalValue& reference = signals.get(reference_);
  if (reference.count != n_reference_) {
    // a not-available value keeps the one in use (as LongitudinalRegression)
    if (std::isfinite(reference.value) && reference.value > 0.0) reference_torque_nm_ = reference.value;
    n_reference_ = reference.count;
  }
  for (Channel* c : {&speed_, &torque_, &friction_, &gear_, &engaged_, &clutch_, &brake_}) read(*c, signals);
  if (speed_.samples.size() == 0) return;
  const double h = options_.sample_period_s;
  const double horizon = t_s - options_.resample_lag_s;
  const auto grid_t = [h](std::int64_t k) { return static_cast<double>(k) * h; };  // no drift over a long run
  if (!started_ || horizon - grid_t(next_k_) > kMaxCatchUpS) {
    // Start (or restart after a long silence) max_gap_s before the newest speed sample, so that the
    // interval it closes is used.
    next_k_ = static_cast<std::int64_t>(std::ceil(std::max(speed_.samples.newest_t_s() - options_.max_gap_s, 0.0) / h));
    if (started_) restart();
    started_ = true;
  }
  while (grid_t(next_k_) <= horizon) {
    const double t_k = grid_t(next_k_);
    // Wait for the frames after t_k (a late or dropped one) until the gap is a hole anyway.
    const bool complete = speed_.samples.newest_t_s() >= t_k && torque_.samples.newest_t_s() >= t_k;
    if (!complete && t_s - t_k < options_.max_gap_s + options_.resample_lag_s) break;
    process(t_k);
    ++next_k_;
  }
}

double WheelTorqueLine::speed_mps(double t_s) const { return speed_.samples.interpolate(t_s) * speed_scale_; }

double WheelTorqueLine::net_torque_nm(double t_s) const {
  const double friction = friction_.index == SignalSet::kAbsent ? 0.0 : friction_.samples.hold(t_s);
  return (torque_.samples.interpolate(t_s) - friction) * reference_torque_nm_;
}

void WheelTorqueLine::restart() {
  ++restarts_;
  speeds_ = 0;
  x_filter_.clear();
  y_filter_.clear();
}

void WheelTorqueLine::process(double t_k) {
  const double v = speed_mps(t_k);
  if (!std::isfinite(v)) {
    if (speeds_ > 0 || x_filter_.initialized()) restart();
    return;
  }
  const double v2 = v2_;
  v2_ = v1_;
  v1_ = v;
  if (speeds_ < 2) {
    ++speeds_;
    if (speeds_ == 2) chain_start_s_ = t_k;
    return;
  }
  // The symmetric difference (eq. 5.2) is centred on t_{k−1}: every other signal is read there.
  const double h = options_.sample_period_s;
  const double t_c = t_k - h;
  const double v_c = v2_;
  const double accel = (v - v2) / (2.0 * h);
  const double x = accel / vehicle_.wheel_radius_m;

  const double gear_value = gear_.samples.hold(t_c);
  const double clutch = clutch_.index == SignalSet::kAbsent ? 0.0 : clutch_.samples.hold(t_c);
  const double brake = brake_.index == SignalSet::kAbsent ? 0.0 : brake_.samples.hold(t_c);
  const bool gear_known = std::isfinite(gear_value) && std::abs(gear_value - std::round(gear_value)) < 1e-6;
  const int gear_in = gear_known ? static_cast<int>(std::round(gear_value)) : -1;
  const bool forward = gear_in >= 1 && gear_in <= vehicle_.gear_count();
  bool engaged = forward && clutch == 0.0;
  bool state_known = gear_known && std::isfinite(clutch);
  if (engaged_.index != SignalSet::kAbsent) {
    const double e = engaged_.samples.hold(t_c);
    state_known = state_known && std::isfinite(e);
    engaged = forward && e == 1.0;  // SPN 560 is the faster and the better word on it
  }
  const double torque = net_torque_nm(t_c);
  const double air = air_coeff_ * v_c * v_c * vehicle_.wheel_radius_m;
  double y = -air;
  if (forward) {
    const double k = vehicle_.overall_ratio(gear_in);
    if (engaged) {
      const double eta = vehicle_.driveline_efficiency(gear_in);
      y = torque * k * (torque >= 0.0 ? eta : 1.0 / eta) -
          k * k * (vehicle_.prime_mover_inertia_kgm2 + vehicle_.gearbox_inertia_kgm2) * x - air;
    } else {
      y = -k * k * vehicle_.gearbox_inertia_kgm2 * x - air;  // the gearbox turns with the wheels
    }
  }
  if (!std::isfinite(y) || !state_known || (engaged && !std::isfinite(torque))) {
    restart();  // a NaN must never enter the filters
    return;
  }
  LinePoint p;
  p.t_s = t_c;
  p.x = x_filter_.step(x);
  p.y = y_filter_.step(y);
  p.speed_mps = v_c;
  p.net_torque_nm = engaged ? torque : 0.0;
  p.gear = engaged ? gear_in : 0;
  p.engaged = engaged;
  const int state = engaged ? gear_in : (forward ? -gear_in : 0);
  if (state != state_gear_ || engaged != state_engaged_) {
    state_gear_ = state;
    state_engaged_ = engaged;
    state_since_s_ = t_c;
  }
  p.validity_s = t_c - state_since_s_;
  p.usable = t_c - chain_start_s_ >= options_.settle_s && brake == 0.0 && v_c >= options_.min_speed_mps;
  points_.push_back(p);
}

}  // namespace wb
