#pragma once
/// @file
/// akf: vehicle mass by the adaptive Kalman filter of [Eriksson 2009] (A. Eriksson, "Implementation
/// and Evaluation of a Mass Estimation Algorithm", Masters' Degree Project, KTH / Scania, 2009):
/// F = m·a at 50 Hz from standard J1939 signals, with its wheel-radius filter (§5.1), gear-ratio
/// filter (§5.2), on/off thresholds (§6.1), running-mean output (§6.2) and parametric road-slope
/// compensation (§6.3, eq. 6.1).
///
/// @system Akf
///   inputs   (SignalSnapshot, SI) output_shaft_speed ω_p [rad/s] (ETC1, 100 Hz), actual_engine_torque
///            and nominal_friction_torque [fraction of T_ref] (EEC1 50 Hz, EEC3 4 Hz), engine_speed
///            ω_e [rad/s], wheel_speed v_w [m/s] (CCVS1, the thesis's "vehicle speed"), brake_switch,
///            driveline_engaged (ETC1) or else clutch_switch; read when the bus has them: current_gear
///            (else the quantiser on ω_e/ω_p), front_axle_speed and the rear wheels' relative speeds
///            (wheel slip), engine_reference_torque
///   outputs  Estimate: mass [kg] (the running mean), valid; grade and C_r not estimated
///   state    θ̂ = m [kg] and P [kg²] (the mass filter), r̂_w [m] and P_r [m²] (the radius filter), the
///            first-order low-pass filters of speed and force, the running mean, the slope segment
///   parameters  AkfOptions; NominalVehicle (ratios, η, inertias, C_r, C_dA, ρ, T_ref)
///
/// Every h = 0.02 s (50 Hz, §2.4 "it was decided to make the calculations at that frequency"):
///   resample   each signal is the mean of its frames in (t − h, t], or held (the causal stand-in
///              for Matlab's resample)
///   gear       i_v = ratio of current_gear, or the midpoint quantiser of ω_e/ω_p (§5.2) on a bus
///              without it, and while ETC2 (10 Hz) still says neutral after ETC1 (100 Hz) says engaged
///   speed      v = r̂_w·ω_p/i_0 (the thesis's "vehicle speed measured at the propeller shaft")
///   low-pass   x(k) = (1 − α)·x(k − 1) + α·u(k)  (eq. 3.4; printed x(k + 1) on the right: a typo,
///              the erratum of the extraction followed), on v and on the drive force alike, so the
///              filtered pair obeys the same linear equation; a = (LP[v](k) − LP[v](k − 1))/h (eq. 3.1)
///   force      F_w = M_in·i_v·i_0·η/r̂_w − m_rot·a,   M_in = (SPN 513 − SPN 514)·T_ref
///              m_rot = ((J_e + J_gb)·(i_v·i_0)² + J_w)/r̂_w²
///              (eq. 4.11 corrected: the retarder's sign, printed −(… − M_ret), is moot here, no
///              retarder torque is on the bus and the brake switch gates the retarder off with the
///              brakes; J_f is not in NominalVehicle, it is lumped into J_gb/J_w.) η = η_g·η_0 with
///              use_driveline_efficiency, else 1: the thesis's lossless driveline, the default
///              (η → 1/η for negative torque). With the driveline open F_w = −(J_w + J_gb·(i_v·i_0)²)/r̂_w²·a
///              (J_gb in a gear only): no torque reaches the wheels, which keeps the filtered pair
///              consistent through a shift. Open below min_speed is a launch (the clutch may slip and
///              pass torque): it counts as a disturbance, like the brake.
///   total      F_tot = F_w − θ̂·g·C_r − ½·ρ·C_dA·v²   (§6.2: F_slope = 0; the implicit mass of
///              F_roll taken from the last estimate, as F_lat is in the thesis; F_lat = 0: the bus has
///              no lateral acceleration)
///   filter     θ(t+1) = θ(t) + w, F_tot = a·θ + e  (eq. 3.5–3.9, Ljung's adaptive KF): every tick
///              P += Q (unless freeze_p_when_gated and the gate is shut); on a valid tick the
///              measurement update with H = a, R; else K = 0 (θ̂ held, §6.2)
///   output     m̂ = running mean of θ̂ over the valid ticks ("hits"), after burn_in_s of them; with
///              the slope compensation (6.1) applied to each engaged segment that a shift closes:
///              m_c = m_e·(1 + a_g·c), a_g = the mean acceleration over the open driveline
///              (Δv/Δt of the unfiltered speed between its second and last open tick: the end ticks
///              hold frames under torque), clamped to a factor in [0.5, 2], applied when the last hit is at most
///              slope_max_gap_s before the driveline opened; with slope_remove_resistance the
///              modelled coasting deceleration g·C_r + F_air/m̂ is taken out of a_g first, so a_g
///              estimates −g·sin α alone; c fixed or, with adaptive_slope_constant, Σa/Σa² of the
///              segment (the least-squares value the extraction derives, §3.6).
///   radius     r(t+1) = r(t) + w_r, v_w = ω_w·r + e_r, ω_w = ω_p/i_0 (§5.1, eq. 5.1), at each CCVS1
///              frame above min_speed, low Q. On this bus both v_w and ω_p come from the driven wheels,
///              so r̂_w learns the speed signal's calibration (the extraction's caveat): the nominal
///              radius times any scale error of the speed sensor.
///
/// On/off thresholds (§6.1; the thesis gives none of the values, all are parameters): the driveline
/// engaged (driveline_engaged = 1, or the clutch switch released on a bus without ETC1) in a gear;
/// brake switch released; v ≥ min_speed; clutch slip |ω_e − i_v·ω_p|/ω_e ≤ max_clutch_slip; wheel
/// slip (mean rear relative speed)/front axle speed ≤ max_wheel_slip when the bus carries them; every
/// signal fresh (output shaft and torque within 0.1 s, the rest within 0.5 s; NaN never enters a
/// filter, the filters restart). After a brake, slip, launch (the driveline open below min_speed)
/// or missing data the conditions must hold settle_s before a tick counts (the low-pass filters
/// hold what they saw), after a shift not: the filtered pair stayed consistent.
///
/// Validity: valid once min_valid_s of valid ticks (after the burn-in) are in the mean, and while
/// √P ≤ max_std_fraction·θ̂ (the filter has been excited: constant signals leave P at P(0) + k·Q).

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/signal_snapshot.hpp"
#include "estimators/estimator.hpp"
#include "estimators/gear_ratio_quantiser.hpp"
#include "estimators/kalman_filter.hpp"
#include "estimators/nominal_vehicle.hpp"

namespace wb {

/// Options of akf, SI (the registry converts km/h). The thesis discloses only θ(0); every other
/// default is derived (its derivation beside it, and in docs/estimators/akf.md).
struct AkfOptions {
  double sample_period_s = 0.02;     ///< h [s]: 50 Hz ([Eriksson 2009] §2.4)
  double initial_mass_kg = 30000.0;  ///< θ(0) [kg] ([Eriksson 2009] §6.2)
  /// P(0) [kg²]: (15 t)², a start 30 t for vehicles of 8-40 t (the thesis's range) is ±1σ.
  double p0_mass_kg2 = 2.25e8;
  /// Q [kg² per tick]: "a high Q" (§6.2). With R below and a typical |a| of 0.3 m/s² the filter's
  /// memory is √(R/(Q·a²)) ≈ 1300 ticks ≈ 27 s of valid driving: converged within a minute (C2).
  double process_noise_kg2 = 25.0;
  /// R [N²]: (2 kN)²: the force error of a tick, from 1 % of T_ref torque noise and quantisation in
  /// the low gears (≈ 1.6 kN for the tractor in first) and m·σ_a of the filtered acceleration.
  double measurement_noise_n2 = 4.0e6;
  double lowpass_alpha = 0.05;       ///< α of eq. 3.4 [-] in (0, 1]: 0.05 at 50 Hz is a 0.41 Hz cut-off
  double min_speed_mps = 10.0 / 3.6; ///< no calculation below this speed [m/s] (§6.1)
  double max_clutch_slip = 0.05;     ///< |ω_e − i_v·ω_p|/ω_e above this: off (§6.1) [-]
  double max_wheel_slip = 0.05;      ///< driven-wheel slip above this: off (§6.1) [-]
  double settle_s = 2.0;             ///< conditions must hold this long after a brake, slip or gap [s] (≈ 5 filter time constants)
  bool use_driveline_efficiency = false;  ///< false: η = 1, the thesis's lossless eq. 4.11 (its +bias); true: nominal η_g·η_0
  bool freeze_p_when_gated = false;  ///< false: P += Q on every tick (the filter's time update); true: P held while off
  double slope_constant_s2pm = 2.5;  ///< c of eq. 6.1 [s²/m]: ≈ 1/ā with ā ≈ 0.4 m/s², a heavy truck's in-gear acceleration; 0: off
  bool adaptive_slope_constant = false;  ///< c = Σa/Σa² of each segment instead of the constant
  double slope_max_gap_s = 2.0;      ///< eq. 6.1 only if the last hit is this close before the shift [s]
  bool slope_remove_resistance = true;  ///< take g·C_r + F_air/m̂ out of a_g (else a flat road reads as a descent)
  double burn_in_s = 0.0;            ///< valid time left out of the mean [s]: 0, the thesis's plain mean
  double min_valid_s = 20.0;         ///< valid time in the mean before the estimate is valid [s]
  /// valid only while √P ≤ this fraction of θ̂ [-]: the filter has learnt something (P shrinks only
  /// with excitation; constant signals leave it at P(0))
  double max_std_fraction = 0.1;
  double radius_p0_m2 = 2.5e-3;      ///< P_r(0) [m²]: (5 cm)², a tyre size off the nominal
  double radius_process_noise_m2 = 1e-10;  ///< Q_r [m² per frame]: "a low Q" (§5.1): 1e-5 m/√frame
  double radius_measurement_noise_m2ps2 = 4e-4;  ///< R_r [(m/s)²]: the wheel speed's σ of 0.02 m/s
  /// Throws InputError naming the first invalid option.
  void validate() const;
};

/// What akf has done so far, for traces, tests and studies.
struct AkfDiagnostics {
  std::uint64_t ticks = 0;            ///< 50 Hz ticks processed
  std::uint64_t hits = 0;             ///< valid ticks: measurement updates of the mass filter
  std::uint64_t invalid_ticks = 0;    ///< ticks with missing or stale data (filters restarted)
  std::uint64_t gated_brake = 0;      ///< ticks off for the brake
  std::uint64_t gated_driveline = 0;  ///< ticks off for an open driveline (shift, neutral, clutch)
  std::uint64_t gated_speed = 0;      ///< ticks off below min_speed
  std::uint64_t gated_clutch_slip = 0;  ///< ticks off for clutch slip
  std::uint64_t gated_wheel_slip = 0;   ///< ticks off for wheel slip
  std::uint64_t gated_settling = 0;   ///< ticks off while settling
  std::uint64_t quantised_gears = 0;  ///< ticks whose gear came from the quantiser
  std::uint64_t slope_corrections = 0;  ///< segments corrected by eq. 6.1
  std::uint64_t radius_updates = 0;   ///< updates of the radius filter
  std::uint64_t p_losses = 0;         ///< updates that found P not positive definite (repaired)
  double filter_mass_kg = 0.0;        ///< θ̂, the Kalman filter's state [kg]
  double filter_variance_kg2 = 0.0;   ///< its P [kg²]
  double wheel_radius_m = 0.0;        ///< r̂_w [m]
  double uncompensated_mean_kg = 0.0; ///< the plain running mean of θ̂ (no eq. 6.1) [kg]; NaN before a hit
  int gear = 0;                       ///< gear of the last tick (0: none)
  bool engaged = false;               ///< the driveline was engaged in the last tick
  double lossless_drive_force_n = 0.0;  ///< M_in·i_v·i_0/r̂_w of the last tick, before η [N]
  double efficiency_applied = 1.0;    ///< the factor η (or 1/η, or 1) applied to it [-]
  double accel_mps2 = 0.0;            ///< a of the last tick [m/s²]
  double speed_mps = 0.0;             ///< v = r̂_w·ω_p/i_0 of the last tick [m/s]
  double force_n = 0.0;               ///< F_tot of the last tick [N]
  double last_slope_accel_mps2 = 0.0; ///< a_g of the last corrected segment [m/s²]
};

/// Mass by the adaptive Kalman filter of [Eriksson 2009] (see file comment).
class Akf final : public Estimator {
 public:
  /// An estimator called `name` for `vehicle` (validated), reading a bus that carries `signals`
  /// (InputError, naming it, for a signal it needs that the bus lacks), with `options` (validated).
  Akf(std::string name, const NominalVehicle& vehicle, const SignalSet& signals, const AkfOptions& options);

  /// Reads the frame at t_s; runs every 50 Hz tick due before it.
  void update(double t_s, const SignalSnapshot& signals) override;
  /// Current mass (grade and C_r are not estimated: NaN, not valid).
  Estimate estimate() const override { return estimate_; }
  /// Instance name.
  const std::string& name() const override { return name_; }
  /// Counters and internals.
  const AkfDiagnostics& diagnostics() const { return diagnostics_; }
  /// The options it was built with.
  const AkfOptions& options() const { return options_; }

 private:
  /// One resampled signal: the mean of its frames within the tick, or the last value held.
  struct Resampled {
    std::size_t index = SignalSet::kAbsent;
    std::uint64_t seen = 0;      // frames counted so far
    double sum = 0.0;            // of the frames within the current tick
    int n = 0;
    double value = std::nan("");  // the tick's value
    double last = std::nan("");   // the last frame's value
    double t_s = -1.0;           // time of the last frame [s]
    void absorb(const SignalSnapshot& s);
    void close_tick();
    bool fresh(double now_s, double max_age_s) const { return std::isfinite(value) && t_s >= 0.0 && now_s - t_s <= max_age_s; }
  };
  /// Eq. 3.4, first order.
  struct FirstOrderLowPass {
    double alpha = 1.0;
    double y = 0.0;
    bool initialized = false;
    double step(double u) {
      y = initialized ? (1.0 - alpha) * y + alpha * u : u;
      initialized = true;
      return y;
    }
  };
  std::vector<Resampled*> resampled();
  void tick(double t_s);
  void time_update(bool valid);
  void update_radius(const SignalValue& wheel_speed);
  int gear_at(double t_s);
  bool engaged_at(double t_s, int gear) const;
  bool wheel_slipping(double t_s) const;
  void track_driveline(bool engaged, double t_s, double v);
  void close_segment(double a_g);
  void add_hit(double t_s, double theta, double a);
  void restart_filters();
  double output_mass() const;
  void refresh_estimate();

  std::string name_;
  AkfOptions options_;
  NominalVehicle vehicle_;
  GearRatioQuantiser quantiser_;
  KalmanFilter<1> mass_filter_;
  KalmanFilter<1> radius_filter_;

  // the signals, each resampled to the tick (index kAbsent: not on the bus)
  Resampled shaft_, torque_, engine_speed_, friction_, brake_, engaged_, clutch_, gear_, front_axle_, rear_left_,
      rear_right_;
  std::size_t wheel_speed_, reference_;
  std::uint64_t n_wheel_speed_ = 0;
  double reference_torque_nm_;

  double radius_m_;                 // r̂_w in use [m]
  double next_tick_s_ = std::nan("");
  FirstOrderLowPass speed_lp_, force_lp_;  // of the acceleration and of the force
  double last_speed_ = 0.0;
  bool have_speed_ = false;
  double consistent_since_s_ = std::nan("");  // since when the filters saw only what the model explains

  // running mean over hits; the current engaged segment apart (eq. 6.1 may correct it)
  std::uint64_t burn_in_ticks_;
  std::uint64_t mean_hits_ = 0;
  double closed_sum_ = 0.0, closed_raw_sum_ = 0.0;
  double segment_sum_ = 0.0, segment_accel_sum_ = 0.0, segment_accel2_sum_ = 0.0;
  std::uint64_t segment_hits_ = 0;
  double last_hit_s_ = -1e300;
  // the open-driveline interval of the slope compensation
  bool was_engaged_ = false;
  bool open_tracked_ = false;
  int open_ticks_ = 0;
  double open_start_s_ = 0.0, open_start_speed_ = 0.0, open_end_s_ = 0.0, open_end_speed_ = 0.0;
  double open_rotating_kg_ = 0.0;  // m_rot with the driveline open [kg]
  bool shift_braked_ = false;  // the brake was on during the open interval: a_g is not the slope's

  Estimate estimate_;
  AkfDiagnostics diagnostics_;
};

}  // namespace wb
