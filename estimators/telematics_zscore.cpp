#include "estimators/telematics_zscore.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "estimators/estimator_registry.hpp"

namespace wb {
namespace {

constexpr double kStandstillMps = 0.5;  // below this the truck stands (trip break)

void check(bool ok, const char* key, double value, const char* range) {
  require_input(ok, std::string("telematics_zscore: ") + key + " = " + std::to_string(value) + " is outside " + range);
}


// The registry entry, in the seed's units (km/h, rpm, %).
std::vector<ParameterSpec> telematics_zscore_parameters() {
  const TelematicsZscoreOptions d;
  using P = ParameterSpec;
  return {
      P::number("row_period_s", d.row_period_s, 0.1, 10.0, "row period of the telematics log the bus is resampled to [s] ([RTME 2023] §1: 1 Hz)"),
      P::number("min_speed_kmh", d.min_speed_mps / kKmhToMps, 0.0, 200.0, "wheel-based speed gate, lower [km/h] ([RTME 2023] Table 5: 40)"),
      P::number("max_speed_kmh", d.max_speed_mps / kKmhToMps, 0.0, 200.0, "wheel-based speed gate, upper [km/h] (Table 5: 75)"),
      P::number("min_engine_speed_rpm", d.min_engine_speed_radps / kRpmToRadPerS, 0.0, 5000.0,
                "engine speed gate: only above this [rpm] (Table 5: 1200)"),
      P::number("min_torque_pct", d.min_torque / kPercent, -125.0, 125.0, "actual engine % torque gate, lower [%] (Table 5: 40)"),
      P::number("max_torque_pct", d.max_torque / kPercent, -125.0, 125.0, "actual engine % torque gate, upper [%] (Table 5: 90)"),
      P::number("min_grade_pct", d.min_grade / kPercent, -30.0, 30.0, "GPS altitude grade gate, lower [%] (Table 5: 0)"),
      P::number("max_grade_pct", d.max_grade / kPercent, -30.0, 30.0, "GPS altitude grade gate, upper [%] (Table 5: 1.5)"),
      P::number("min_altitude_step_m", d.min_altitude_step_m, -100.0, 100.0,
                "altitude difference between rows, lower, inclusive [m] (Table 4: 0)"),
      P::number("max_altitude_step_m", d.max_altitude_step_m, -100.0, 100.0,
                "altitude difference between rows, upper, exclusive [m] (Table 4: 6)"),
      P::integer("accel_rows", d.accel_rows, 1, 10, "rows the speed difference of the acceleration spans [-] (eq. 13: 1 s; the text also says 6 s)"),
      P::integer("min_samples", d.min_samples, 1, 1000, "samples before a trip's mass is valid [-] (§2.2.5: 5)"),
      P::integer("max_samples", d.max_samples, 1, 100000, "samples kept per trip, the first ones [-] (§2.2.5: 50)"),
      P::integer("selection", static_cast<long long>(d.selection), 0, 2,
                 "trip mass: 0 the sample of smallest |z| (§2.3, eq. 15), 1 the mean, 2 the median [-]"),
      P::number("trip_break_s", d.trip_break_s, 0.0, 1.0e6, "a standstill this long ends the trip [s]; 0: the run is one trip"),
  };
}

std::unique_ptr<Estimator> make_telematics_zscore(const EstimatorContext& c) {
  const EstimatorParameters& p = c.parameters;
  TelematicsZscoreOptions o;
  o.row_period_s = p.number("row_period_s");
  o.min_speed_mps = p.number("min_speed_kmh") * kKmhToMps;
  o.max_speed_mps = p.number("max_speed_kmh") * kKmhToMps;
  o.min_engine_speed_radps = p.number("min_engine_speed_rpm") * kRpmToRadPerS;
  o.min_torque = p.number("min_torque_pct") * kPercent;
  o.max_torque = p.number("max_torque_pct") * kPercent;
  o.min_grade = p.number("min_grade_pct") * kPercent;
  o.max_grade = p.number("max_grade_pct") * kPercent;
  o.min_altitude_step_m = p.number("min_altitude_step_m");
  o.max_altitude_step_m = p.number("max_altitude_step_m");
  o.accel_rows = static_cast<int>(p.integer("accel_rows"));
  o.min_samples = static_cast<int>(p.integer("min_samples"));
  o.max_samples = static_cast<int>(p.integer("max_samples"));
  o.selection = static_cast<TripSelection>(p.integer("selection"));
  o.trip_break_s = p.number("trip_break_s");
  return std::make_unique<TelematicsZscore>(c.name, c.vehicle, c.signals, o);
}

const EstimatorRegistration kRegistration{EstimatorInfo{
    "telematics_zscore",
    "mass from 1 Hz telematics rows: the gates of Tables 4-5, the force balance per row with GPS-altitude grade, "
    "one mass per trip by z-score ([RTME 2023] §2.2-2.3)",
    {{bus_signal::kWheelSpeed},
     {bus_signal::kEngineSpeed},
     {bus_signal::kActualEngineTorque},
     {bus_signal::kCurrentGear},
     {bus_signal::kGnssAltitude},
     {bus_signal::kGnssLatitude},
     {bus_signal::kGnssLongitude}},
    telematics_zscore_parameters(),
    make_telematics_zscore}};

}  // namespace

double haversine_distance_m(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg) {
  const double phi1 = lat1_deg * kDegToRad;
  const double phi2 = lat2_deg * kDegToRad;
  const double s_lat = std::sin(0.5 * (phi2 - phi1));
  const double s_lon = std::sin(0.5 * (lon2_deg - lon1_deg) * kDegToRad);
  const double h = s_lat * s_lat + std::cos(phi1) * std::cos(phi2) * s_lon * s_lon;
  return 2.0 * kEarthRadiusM * std::asin(std::sqrt(std::min(1.0, h)));
}

void TelematicsZscoreOptions::validate() const {
  check(std::isfinite(row_period_s) && row_period_s > 0.0, "row_period_s", row_period_s, "(0, inf)");
  check(std::isfinite(min_speed_mps) && min_speed_mps >= 0.0, "min_speed_mps", min_speed_mps, "[0, inf)");
  check(std::isfinite(max_speed_mps) && max_speed_mps >= min_speed_mps, "max_speed_mps", max_speed_mps, "[min_speed_mps, inf)");
  check(std::isfinite(min_engine_speed_radps) && min_engine_speed_radps >= 0.0, "min_engine_speed_radps",
        min_engine_speed_radps, "[0, inf)");
  check(std::isfinite(min_torque), "min_torque", min_torque, "the finite numbers");
  check(std::isfinite(max_torque) && max_torque >= min_torque, "max_torque", max_torque, "[min_torque, inf)");
  check(std::isfinite(min_grade), "min_grade", min_grade, "the finite numbers");
  check(std::isfinite(max_grade) && max_grade >= min_grade, "max_grade", max_grade, "[min_grade, inf)");
  check(std::isfinite(min_altitude_step_m), "min_altitude_step_m", min_altitude_step_m, "the finite numbers");
  check(std::isfinite(max_altitude_step_m) && max_altitude_step_m > min_altitude_step_m, "max_altitude_step_m",
        max_altitude_step_m, "(min_altitude_step_m, inf)");
  check(accel_rows >= 1 && accel_rows < static_cast<int>(11), "accel_rows", accel_rows, "[1, 10]");
  check(min_samples >= 1, "min_samples", min_samples, "[1, inf)");
  check(max_samples >= min_samples, "max_samples", max_samples, "[min_samples, inf)");
  const int s = static_cast<int>(selection);
  check(s >= 0 && s <= 2, "selection", s, "{0, 1, 2}");
  check(std::isfinite(trip_break_s) && trip_break_s >= 0.0, "trip_break_s", trip_break_s, "[0, inf)");
}

TelematicsZscore::TelematicsZscore(std::string name, const NominalVehicle& vehicle, const SignalSet& signals,
                                   const TelematicsZscoreOptions& options)
    : name_(std::move(name)),
      options_((options.validate(), options)),
      vehicle_((vehicle.validate(), vehicle)),
      air_coeff_(0.5 * vehicle.air_density_kgpm3 * vehicle.drag_area_m2),
      engine_inertia_(vehicle.prime_mover_inertia_kgm2 + vehicle.gearbox_inertia_kgm2),
      wheel_mass_(vehicle.wheel_inertia_kgm2 / (vehicle.wheel_radius_m * vehicle.wheel_radius_m)),
      reference_torque_nm_(vehicle.reference_torque_nm > 0.0 ? vehicle.reference_torque_nm : std::nan("")),
      speed_(signals.require(bus_signal::kWheelSpeed, "telematics_zscore")),
      engine_(signals.require(bus_signal::kEngineSpeed, "telematics_zscore")),
      torque_(signals.require(bus_signal::kActualEngineTorque, "telematics_zscore")),
      friction_(signals.find(bus_signal::kNominalFrictionTorque)),
      gear_(signals.require(bus_signal::kCurrentGear, "telematics_zscore")),
      brake_(signals.find(bus_signal::kBrakeSwitch)),
      clutch_(signals.find(bus_signal::kClutchSwitch)),
      altitude_(signals.require(bus_signal::kGnssAltitude, "telematics_zscore")),
      latitude_(signals.require(bus_signal::kGnssLatitude, "telematics_zscore")),
      longitude_(signals.require(bus_signal::kGnssLongitude, "telematics_zscore")),
      reference_(signals.find(bus_signal::kEngineReferenceTorque)),
      trip_(static_cast<std::size_t>(options.max_samples)) {
  require_input(vehicle.reference_torque_nm > 0.0 || reference_ != SignalSet::kAbsent,
                "telematics_zscore: the torque is in percent of the reference torque, and neither the bus "
                "(engine_reference_torque) nor the vehicle (reference_torque_nm) has one");
  require_input(vehicle.rolling_resistance_coeff > 0.0,
                "telematics_zscore: the nominal rolling-resistance coefficient must be > 0 (it is the denominator on a flat road)");
}

void TelematicsZscore::update(double t_s, const SignalSnapshot& signals) {
  const SignalValue& reference = signals.get(reference_);
  if (std::isfinite(reference.value) && reference.value > 0.0) reference_torque_nm_ = reference.value;
  if (!(t_s >= static_cast<double>(next_row_) * options_.row_period_s)) return;  // between rows (or a NaN time)
  const auto index = static_cast<std::int64_t>(std::floor(t_s / options_.row_period_s + 1e-9));
  next_row_ = index + 1;
  const Row row = take_row(index, t_s, signals);
  newest_ = (newest_ + 1) % kRing;
  rows_[newest_] = row;
  if (stored_ < kRing) ++stored_;
  ++diagnostics_.rows;

  follow_trip(row);
  double mass_kg = 0.0;
  const RowVerdict verdict = judge(row, mass_kg);
  ++diagnostics_.verdicts[static_cast<std::size_t>(verdict)];
  diagnostics_.last_verdict = verdict;
  if (verdict == RowVerdict::kSample && trip_.add(mass_kg)) {
    diagnostics_.last_sample_mass_kg = mass_kg;
    ++sums_.samples;
    sums_.engine_speed_rpm += row.engine_radps / kRpmToRadPerS;
    sums_.wheel_speed_kmh += row.speed_mps / kKmhToMps;
    sums_.torque_pct += row.torque / kPercent;
    sums_.grade_pct += diagnostics_.last_grade / kPercent;
    refresh_estimate();
  }
}

TelematicsZscore::Row TelematicsZscore::take_row(std::int64_t index, double t_s, const SignalSnapshot& s) {
  Row r;
  r.index = index;
  r.t_s = t_s;
  r.speed_mps = s.value(speed_);
  r.engine_radps = s.value(engine_);
  r.torque = s.value(torque_);
  r.friction = friction_ == SignalSet::kAbsent ? 0.0 : s.value(friction_);  // no SPN 514: indicated torque
  r.gear = s.value(gear_);
  r.brake = brake_ == SignalSet::kAbsent ? 0.0 : s.value(brake_);      // no switch: no pedal
  r.clutch = clutch_ == SignalSet::kAbsent ? 0.0 : s.value(clutch_);
  r.altitude_m = s.value(altitude_);
  r.latitude_deg = s.value(latitude_);
  r.longitude_deg = s.value(longitude_);
  r.fix_count = s.get(altitude_).count;
  return r;
}

const TelematicsZscore::Row* TelematicsZscore::row_back(std::size_t n) const {
  if (n >= stored_) return nullptr;
  const Row& newest = rows_[newest_];
  const Row& r = rows_[(newest_ + kRing - n) % kRing];
  return r.index == newest.index - static_cast<std::int64_t>(n) ? &r : nullptr;
}

void TelematicsZscore::follow_trip(const Row& row) {
  if (options_.trip_break_s <= 0.0 || !std::isfinite(row.speed_mps)) return;
  if (row.speed_mps >= kStandstillMps) {
    standstill_since_s_ = -1.0;
    return;
  }
  if (standstill_since_s_ < 0.0) standstill_since_s_ = row.t_s;
  if (row.t_s - standstill_since_s_ >= options_.trip_break_s && trip_.size() > 0) {
    trip_.clear();  // a new trip, perhaps another load: hold the old mass, no longer valid
    sums_ = TripFeatures{};
    ++diagnostics_.trips;
    diagnostics_.trip_samples = 0;
    estimate_.mass_kg.valid = false;
  }
}

RowVerdict TelematicsZscore::judge(const Row& row, double& mass_kg) {
  const auto n = static_cast<std::size_t>(options_.accel_rows);
  const Row* prev = row_back(1);
  const Row* base = row_back(n);
  const double values[] = {row.speed_mps, row.engine_radps, row.torque, row.friction, row.gear,
                           row.altitude_m, row.latitude_deg, row.longitude_deg, reference_torque_nm_};
  for (const double v : values) {
    if (!std::isfinite(v)) return RowVerdict::kNoData;
  }
  if (!prev || !base || !std::isfinite(base->speed_mps)) return RowVerdict::kNoData;
  // Table 4. A NaN switch counts as pressed.
  if (!(row.clutch == 0.0)) return RowVerdict::kClutch;
  if (!(row.brake == 0.0)) return RowVerdict::kBrake;
  const double gear = std::round(row.gear);
  if (!(row.gear == prev->gear) || gear < 1.0 || gear > static_cast<double>(vehicle_.gear_count())) {
    return RowVerdict::kGearChange;
  }
  // eq. 10 from two consecutive GNSS fixes: a fix the last row already had carries no step
  if (row.fix_count == prev->fix_count || !std::isfinite(prev->altitude_m) || !std::isfinite(prev->latitude_deg) ||
      !std::isfinite(prev->longitude_deg)) {
    return RowVerdict::kNoData;
  }
  const double step_m = row.altitude_m - prev->altitude_m;
  if (!(step_m >= options_.min_altitude_step_m && step_m < options_.max_altitude_step_m)) return RowVerdict::kAltitudeStep;
  // Table 5
  if (row.speed_mps < options_.min_speed_mps || row.speed_mps > options_.max_speed_mps) return RowVerdict::kSpeed;
  const double distance_m = haversine_distance_m(prev->latitude_deg, prev->longitude_deg, row.latitude_deg, row.longitude_deg);
  const double alpha = distance_m > 0.0 ? step_m / distance_m : std::nan("");
  if (std::isfinite(alpha)) diagnostics_.last_grade = alpha;
  if (!(alpha >= options_.min_grade && alpha <= options_.max_grade)) return RowVerdict::kGrade;
  if (!(row.engine_radps > options_.min_engine_speed_radps)) return RowVerdict::kEngineSpeed;
  if (row.torque < options_.min_torque || row.torque > options_.max_torque) return RowVerdict::kTorque;

  // eq. 14 (corrected), everything SI
  const double v = row.speed_mps;  // > 0: the speed gate passed with min_speed ≥ 0 … unless min is 0
  if (!(v > 0.0)) return RowVerdict::kInversion;
  const double ratio_per_m = row.engine_radps / v;  // R = i_g·i_0/r [1/m]
  const double accel = (v - base->speed_mps) / (row.t_s - base->t_s);
  const double net_torque_nm = (row.torque - row.friction) * reference_torque_nm_;
  const double traction_n = net_torque_nm * ratio_per_m * vehicle_.driveline_efficiency(static_cast<int>(gear));
  const double rotating_kg = engine_inertia_ * ratio_per_m * ratio_per_m + wheel_mass_;
  const double theta = std::atan(alpha);
  const double denominator = accel + kGravity * (vehicle_.rolling_resistance_coeff * std::cos(theta) + std::sin(theta));
  const double m = (traction_n - air_coeff_ * v * v - rotating_kg * accel) / denominator;
  if (!(denominator > 0.0) || !std::isfinite(m) || !(m > 0.0)) return RowVerdict::kInversion;
  mass_kg = m;
  return RowVerdict::kSample;
}

TripFeatures TelematicsZscore::trip_features() const {
  TripFeatures f = sums_;
  f.gvw_kg = vehicle_.max_mass_kg;
  if (f.samples == 0) return f;
  const auto n = static_cast<double>(f.samples);
  f.engine_speed_rpm /= n;
  f.wheel_speed_kmh /= n;
  f.torque_pct /= n;
  f.grade_pct /= n;
  return f;
}

void TelematicsZscore::refresh_estimate() {
  diagnostics_.trip_samples = trip_.size();
  const ZScoreSelection::Result r = trip_.select(options_.selection);
  diagnostics_.trip_mean_kg = r.mean_kg;
  diagnostics_.trip_std_kg = r.std_kg;
  diagnostics_.selected_z = r.z;
  if (trip_.size() < static_cast<std::size_t>(options_.min_samples)) return;  // the seed discards such a trip
  estimate_.mass_kg.value = r.mass_kg;
  estimate_.mass_kg.variance = r.variance_kg2;
  estimate_.mass_kg.valid = true;
}

}  // namespace wb
