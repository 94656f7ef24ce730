#pragma once
/// @file
/// telematics_zscore: the "system model" of [RTME 2023] (step 1): the bus resampled to the 1 Hz
/// rows a telematics device logs, the constant and variable filters of its Tables 4 and 5, the
/// per-sample inversion of the longitudinal force balance (eq. 14, corrected) with the grade from
/// GPS altitude (eq. 10), and one mass per trip by z-score selection (eq. 15, ZScoreSelection).
///
/// @system TelematicsZscore
///   inputs   the decoded bus, sampled once per row_period_s (the latest value of each signal at
///            the first frame at or after k·row_period_s): wheel_speed W [m/s], engine_speed E
///            [rad/s], actual_engine_torque Q and nominal_friction_torque F [fraction of T_ref],
///            current_gear G, brake_switch B and clutch_switch C [0/1] (absent: no pedal, read as 0),
///            gnss_altitude A [m], gnss_latitude, gnss_longitude [deg]; engine_reference_torque
///            T_ref [N·m] when the bus sends it (else the nominal vehicle's)
///   outputs  Estimate: mass [kg] (variance: the spread of the trip's samples), valid
///   state    the last rows (speeds for the acceleration), the trip's sample masses
///   parameters  TelematicsZscoreOptions; NominalVehicle (C_r, C_dA, ρ, η per gear, J_e, J_gb, J_w, r, T_ref)
///
/// A row k is a candidate when (first failed gate counted in the diagnostics):
///   Table 4 (constant filters): C = 0, B = 0, G_k = G_{k−1}, 0 ≤ A_k − A_{k−1} < 6 m (the printed
///            "0 > ΔA < 6" read as 0 ≤ ΔA < 6, extraction §3.2)
///   data     a GNSS fix newer than the previous row's, every value finite, rows k−n … k consecutive
///   Table 5 (variable filters): 40 ≤ W ≤ 75 km/h, 0 ≤ α ≤ 0.015, E > 1200 rpm, 40 ≤ Q ≤ 90 %
/// with the grade (eq. 10) α = (A_k − A_{k−1})/d_k, d_k the haversine distance between the two fixes
/// on the sphere of radius kEarthRadiusM (the paper's "Haversine distance·1000" is d in km).
///
/// Per candidate (eq. 14; as printed its inertia term is garbled, the erratum of the extraction §2
/// is followed: the rotating inertia multiplies a, with a plus sign on the resistance side):
///   m = (T_net·R·η − ½·ρ·C_dA·v² − m_rot·a) / (a + g·(C_r·cos θ + sin θ)),   θ = atan α
///   R = E/W (eq. 5: the overall ratio over the radius from the two speeds, not from a gear table)
///   T_net = (Q − F)·T_ref (J1939: SPN 513 − SPN 514 times SPN 544; the paper gives no formula)
///   m_rot = (J_e + J_gb)·R² + J_w/r² (eq. 3 with the gearbox inertia the nominal vehicle has)
///   a = (W_k − W_{k−n})/(t_k − t_{k−n}), n = accel_rows (eq. 13; the paper says 1 s and "every 6 s")
///   η = η_g·η_0 of the gear on the bus (the paper's single η_d; a forward gear is required)
///   C_a = 1: the nominal drag area is the vehicle's own; v = W.
/// A candidate whose denominator is not positive or whose mass is not finite and positive is
/// dropped (counted). The first max_samples candidates of a trip are its samples (the seed keeps
/// 5 to 50 and does not say which 50).
///
/// Trip and validity: a trip ends at a standstill (W < 0.5 m/s) of trip_break_s; its samples are
/// forgotten and the estimate, held, is not valid until the next trip has min_samples. With
/// n ≥ min_samples (the seed's 5: "If less than 5 data points are available, the trip will be
/// discarded"; with two samples both have |Z| = 0.71 and the choice is arbitrary) the estimate is
/// ZScoreSelection's choice, re-selected with every new sample.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/units.hpp"
#include "estimators/estimator.hpp"
#include "estimators/nominal_vehicle.hpp"
#include "estimators/z_score_selection.hpp"

namespace wb {

/// Options of telematics_zscore, SI (the registry converts km/h, rpm and percent). Defaults are
/// [RTME 2023]'s Tables 4 and 5 and §2.2.5.
struct TelematicsZscoreOptions {
  double row_period_s = 1.0;                  ///< the telematics log's row period [s] (the seed's 1 Hz)
  double min_speed_mps = 40.0 * kKmhToMps;         ///< W gate, lower [m/s] (Table 5: 40 km/h)
  double max_speed_mps = 75.0 * kKmhToMps;         ///< W gate, upper [m/s] (Table 5: 75 km/h)
  double min_engine_speed_radps = 1200.0 * kRpmToRadPerS;  ///< E gate, exclusive [rad/s] (Table 5: 1200 rpm)
  double min_torque = 0.40;                   ///< Q gate, lower [fraction of T_ref] (Table 5: 40 %)
  double max_torque = 0.90;                   ///< Q gate, upper [fraction of T_ref] (Table 5: 90 %)
  double min_grade = 0.0;                     ///< D gate, lower [rise/run] (Table 5: 0)
  double max_grade = 0.015;                   ///< D gate, upper [rise/run] (Table 5: 0.015)
  double min_altitude_step_m = 0.0;           ///< ΔA gate, lower, inclusive [m] (Table 4: 0)
  double max_altitude_step_m = 6.0;           ///< ΔA gate, upper, exclusive [m] (Table 4: 6)
  int accel_rows = 1;                         ///< rows the speed difference of a spans, 1…10 (eq. 13: 1 s or 6 s)
  int min_samples = 5;                        ///< samples before a trip's mass is valid (§2.2.5: 5)
  int max_samples = 50;                       ///< samples kept per trip (§2.2.5: 50)
  TripSelection selection = TripSelection::kNearestMean;  ///< how the samples become the trip's mass
  double trip_break_s = 300.0;                ///< a standstill this long ends the trip [s]; 0: one trip
  /// Throws InputError naming the first invalid option.
  void validate() const;
};

/// Why the last row was not a sample, or that it was.
enum class RowVerdict {
  kSample,         ///< passed every gate; its mass is a sample (or the trip is full)
  kNoData,         ///< a value missing or not finite, no earlier row, rows not consecutive, a stale GNSS fix
  kClutch,         ///< Table 4: clutch pressed
  kBrake,          ///< Table 4: brake pressed
  kGearChange,     ///< Table 4: gear changed since the last row (or no forward gear)
  kAltitudeStep,   ///< Table 4: altitude step outside [0, 6) m
  kSpeed,          ///< Table 5: W outside [40, 75] km/h
  kGrade,          ///< Table 5: α outside [0, 0.015]
  kEngineSpeed,    ///< Table 5: E not above 1200 rpm
  kTorque,         ///< Table 5: Q outside [40, 90] %
  kInversion,      ///< the force balance gave no finite, positive mass
};

/// What telematics_zscore has done so far, for traces, tests and studies.
struct TelematicsZscoreDiagnostics {
  std::uint64_t rows = 0;                     ///< 1 Hz rows taken
  std::array<std::uint64_t, 11> verdicts{};   ///< rows by RowVerdict (index = the enum's value)
  std::uint64_t trips = 1;                    ///< trips begun (the first at the start)
  std::size_t trip_samples = 0;               ///< samples of the current trip
  RowVerdict last_verdict = RowVerdict::kNoData;  ///< verdict of the last row
  double last_sample_mass_kg = 0.0;           ///< mass of the last sample [kg]
  double last_grade = 0.0;                    ///< α of the last row that had one [rise/run]
  double trip_mean_kg = 0.0;                  ///< μ of the current trip's samples [kg]
  double trip_std_kg = 0.0;                   ///< σ of the current trip's samples [kg]
  double selected_z = 0.0;                    ///< Z of the selected sample [-]
  /// The verdict count of `v`.
  std::uint64_t count(RowVerdict v) const { return verdicts[static_cast<std::size_t>(v)]; }
};

/// The trip means of the five inputs of [RTME 2023]'s MLP (§2.4.2) over the trip's samples (the rows
/// that passed every filter and were kept): what the `mlp` estimator predicts from.
struct TripFeatures {
  std::size_t samples = 0;         ///< samples averaged
  double engine_speed_rpm = 0.0;   ///< mean E [rpm]
  double wheel_speed_kmh = 0.0;    ///< mean W [km/h]
  double torque_pct = 0.0;         ///< mean actual engine % torque Q [%]
  double gvw_kg = 0.0;             ///< the vehicle model M, as its gross vehicle weight rating [kg] (VIN character 4)
  double grade_pct = 0.0;          ///< mean altitude grade D [%]
};

/// [RTME 2023]'s gated 1 Hz force balance with per-trip z-score selection (see file comment).
class TelematicsZscore final : public Estimator {
 public:
  /// An estimator called `name` for `vehicle` (validated), reading a bus that carries `signals`
  /// (InputError without one it needs), with `options` (validated).
  TelematicsZscore(std::string name, const NominalVehicle& vehicle, const SignalSet& signals,
                   const TelematicsZscoreOptions& options);

  /// Reads the bus at t_s; takes a row when t_s has reached the next row time.
  void update(double t_s, const SignalSnapshot& signals) override;
  /// Current mass.
  Estimate estimate() const override { return estimate_; }
  /// Instance name.
  const std::string& name() const override { return name_; }
  /// Counters and the last row's internals.
  const TelematicsZscoreDiagnostics& diagnostics() const { return diagnostics_; }
  /// The current trip's sample masses.
  const ZScoreSelection& trip() const { return trip_; }
  /// The current trip's mean inputs for the MLP.
  TripFeatures trip_features() const;

 private:
  /// One logged row (values in SI as decoded).
  struct Row {
    std::int64_t index = -1;  // k, row time k·row_period_s
    double t_s = 0.0;
    double speed_mps = 0.0, engine_radps = 0.0, torque = 0.0, friction = 0.0;
    double clutch = 0.0, brake = 0.0, gear = 0.0;
    double altitude_m = 0.0, latitude_deg = 0.0, longitude_deg = 0.0;
    std::uint64_t fix_count = 0;  // frames of gnss_altitude so far
  };
  static constexpr std::size_t kRing = 11;  // accel_rows ≤ 10, plus the current row

  Row take_row(std::int64_t index, double t_s, const SignalSnapshot& signals);
  RowVerdict judge(const Row& row, double& mass_kg);
  void follow_trip(const Row& row);
  const Row* row_back(std::size_t n) const;  // the row n before the newest, if it is consecutive
  void refresh_estimate();

  std::string name_;
  TelematicsZscoreOptions options_;
  NominalVehicle vehicle_;
  double air_coeff_;      // ½·ρ·C_dA [kg/m]
  double engine_inertia_; // J_e + J_gb [kg·m²]
  double wheel_mass_;     // J_w/r² [kg]
  double reference_torque_nm_;
  std::size_t speed_, engine_, torque_, friction_, gear_, brake_, clutch_, altitude_, latitude_, longitude_, reference_;
  std::int64_t next_row_ = 0;
  std::array<Row, kRing> rows_{};
  std::size_t newest_ = 0;
  std::size_t stored_ = 0;
  double standstill_since_s_ = -1.0;
  ZScoreSelection trip_;
  TripFeatures sums_;  // sums over the trip's samples (means in trip_features())
  Estimate estimate_;
  TelematicsZscoreDiagnostics diagnostics_;
};

/// Great-circle distance between two points on the sphere of radius kEarthRadiusM, by the haversine
/// formula [m] (the paper's eq. 10 names the formula, without giving it).
double haversine_distance_m(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg);

}  // namespace wb
