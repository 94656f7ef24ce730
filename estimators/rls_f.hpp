#pragma once
/// @file
/// rls_f: the rolling-resistance coefficient f of a tracked vehicle by RLS with forgetting, from
/// the engine torque, on screened stretches of steady straight driving ([Jia 2023] §2, §3, §5).
///
/// @system RlsF
///   inputs   the decoded bus: wheel_speed v [m/s] (CCVS1, sprocket speed × r); actual_engine_torque
///            and nominal_friction_torque [fraction of T_ref] (EEC1, EEC3), engine_reference_torque
///            T_ref [N·m] (EC1) when carried; current_gear [-]; clutch_switch, brake_switch [0/1],
///            driveline_engaged [0/1] when carried; gnss_speed [m/s], gnss_latitude and
///            gnss_longitude [deg] when carried (j1939_truck_gnss); longitudinal_accel [m/s²]
///            (specific force) when carried. Any may be NaN or never received.
///   outputs  Estimate::rolling_resistance_coeff f̂ [-] (value, valid); mass and grade are not
///            estimated (the method takes m as known and the road as level): NaN, not valid
///   state    f̂ and its normalised covariance (MultiForgettingRls<1>), the speed fusion filter
///            (x̂ = [p, v, a]), the data container of the current screened stretch, the heading chord
///   parameters  RlsFOptions; NominalVehicle (m, r, i_g, η_g, C_dA, ρ, inertias, T_ref)
///
/// Regression ([Jia 2023] eq. 3 and §2 "y(t)", "θ(t)"), one sample per CCVS1 wheel-speed frame:
///   y_k = T̄_k·i_g·η_g/r − ½ρ·C_dA·v̄_k² − m·g·sin α − (m + m_rot(g))·â_k,   h_k = m·g·cos α,
///   y_k = h_k·f + e_k
/// T̄_k = (SPN 513 − SPN 514)·T_ref averaged over the torque frames of the wheel-speed interval
/// (η → 1/η when T̄ < 0); v̄² = (v_{k−1}² + v_{k−1}·v_k + v_k²)/3 (the interval mean for linear v);
/// â_k the speed fusion filter's acceleration; ½ρ·C_dA·v² is the seed's C_D·A·v²/21.15 with v in km/h.
/// δ·m is taken per gear from the nominal inertias, m + m_rot(g) (NominalVehicle::reflected_mass_kg):
/// the seed's δ̄ = 1.24 is their average over the five gears (tracked_31t.toml), and a δ of the
/// wrong gear costs Δf = Δδ·a/g, 0.016 at a = 0.4 m/s² between 1st and 5th.
/// Both sides are divided by m·g before the RLS (y/(m·g), cos α), so P is dimensionless.
///
/// RLS (eqs. 5–8 with the parameter and the regressor named the usual way round: the seed swaps
/// φ and θ, and prints P for C in eq. 6; see the extraction's corrected form): scalar RLS with
/// forgetting λ = 0.98 per update, i.e. MultiForgettingRls<1> (the same recursion), f̂ projected
/// onto [0, max_coeff].
///
/// Screening ([Jia 2023] §3 and Figure 8), a "container" of samples that is emptied whenever a rule
/// fails; the RLS is fed only once the container spans more than settle_s (t_s = 10 s), first with
/// the buffered samples, then sample by sample while the rules hold:
///   1. slope |α| ≤ α_th = 3°: the seed's gyroscope pitch. No shipped catalog carries a pitch (VDS
///      sends SPN 583 as not available), so α is the grade the estimator is told (grade_rad,
///      default level) and the rule only refuses a grade told above α_th; a real slope goes into f̂
///      as Δf ≈ sin α (+0.01 per 1 % grade). See docs/estimators/rls_f.md, Known limits.
///   2. clutch engaged: the seed's clutch cylinder travel clh_x ≤ 18 mm; the bus carries the clutch
///      switch (0 = released) and, on J1939, SPN 560 driveline engaged (1), a forward gear that did
///      not change over the interval; |â| ≤ a_th = 0.4 m/s² throughout the container.
///   3. straight driving |ψ − ψ_0| ≤ γ_th = 5°, ψ the bearing of GNSS chords of at least
///      heading_chord_m, ψ_0 the stretch's first chord. The seed's rule compares the first and the
///      last moment of a stretch, which is not causal; here each sample waits (pending) for the
///      chord that covers it, which confirms it into the container or empties both, so a turn's
///      first metres do not get in before a chord sees it. A sample no chord confirms within 60 s
///      (a GNSS outage, a crawl) goes in unchecked; without GNSS position on the bus the rule is
///      not applied.
///   Added here (the seed has neither, the extraction §6.2.7 notes their absence): the brake switch
///   released, and v ≥ min_speed (a standstill has no rolling resistance to see); and every sample's
///   data present (a NaN, or a wheel-speed gap longer than 2.5 speed periods, empties the container
///   and restarts the filter).
/// The RLS carries f̂ over from one stretch to the next (the seed does not say; a restart would
/// throw away what the last stretch learnt).
///
/// Validity: valid once min_updates RLS updates have been made (default 50 = 1/(1 − λ), the RLS's
/// memory); then valid for good, held between stretches.

#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <utility>

#include "core/units.hpp"
#include "estimators/estimator.hpp"
#include "estimators/multi_forgetting_rls.hpp"
#include "estimators/nominal_vehicle.hpp"
#include "estimators/speed_fusion_filter.hpp"

namespace wb {

/// Options of rls_f, SI (the registry converts km/h and degrees).
struct RlsFOptions {
  double lambda = 0.98;              ///< RLS forgetting factor per update, (0, 1] ([Jia 2023] §2)
  double initial_coeff = 0.0;        ///< start f̂ [-]; 0: the nominal vehicle's coefficient
  /// initial normalised covariance [-]: prior variance of f (σ ≈ 0.02) over the per-sample equation
  /// error in f (σ ≈ 0.002, torque quantisation): 100, so the first stretch outweighs the prior.
  double p0 = 100.0;
  double max_coeff = 0.3;            ///< projection of f̂ onto [0, max_coeff] [-]
  double mass_kg = 0.0;              ///< the mass the method takes as known [kg]; 0: the nominal unladen mass
  double grade_rad = 0.0;            ///< the road grade the method takes as known [rad] (the bus has no pitch)
  double max_pitch_rad = 3.0 * kDegToRad;  ///< α_th [rad] ([Jia 2023] §3: 3°)
  double max_accel_mps2 = 0.4;       ///< a_th [m/s²] ([Jia 2023] §3)
  double settle_s = 10.0;            ///< t_s: the container must span more than this [s] ([Jia 2023] §3)
  double max_heading_change_rad = 5.0 * kDegToRad;  ///< γ_th [rad] ([Jia 2023] §3: 5°)
  double heading_chord_m = 25.0;     ///< shortest GNSS chord a heading is taken from [m]
  double min_speed_mps = 3.0 * kKmhToMps;  ///< no sample below this speed [m/s] (not in the seed)
  double speed_period_s = 0.1;       ///< nominal wheel-speed frame period [s]; a gap > 2.5 of them restarts
  std::uint32_t min_updates = 50;    ///< RLS updates before f̂ is valid [-]
  SpeedFusionFilter::Options filter;  ///< Q, R, P0 of the speed fusion filter ([Jia 2023] §3)
  /// Throws InputError naming the first invalid option.
  void validate() const;
};

/// What rls_f has done so far, for traces, tests and studies.
struct RlsFDiagnostics {
  std::uint64_t samples = 0;          ///< wheel-speed intervals seen
  std::uint64_t screened_samples = 0; ///< samples that passed every screening rule (into the container)
  std::uint64_t updates = 0;          ///< RLS updates made
  std::uint64_t stretches = 0;        ///< containers that reached settle_s (stretches used)
  std::uint64_t heading_rejections = 0;  ///< GNSS chords that broke a stretch (heading rule)
  std::uint64_t filter_restarts = 0;  ///< speed fusion filter restarts after missing data
  double accel_mps2 = 0.0;            ///< â of the last sample [m/s²]
  double heading_rad = 0.0;           ///< last GNSS chord bearing, clockwise from north [rad] (NaN: none)
  double instant_coeff = 0.0;         ///< y/h of the last screened sample: the seed's f of eq. 3 [-]
};

/// One sample as it goes into the RLS: eq. 3's terms, for an estimator that builds on rls_f's
/// screening (gabp_torque replaces the torque).
struct RlsFSample {
  double t_s = 0.0;           ///< time of the wheel-speed frame that closed the interval [s]
  int gear = 0;               ///< forward gear engaged [-]
  double torque_nm = 0.0;     ///< T̄: the bus's net engine torque over the interval [N·m]
  double resistance_n = 0.0;  ///< ½ρC_dA·v̄² + m·g·sin α + (m + m_rot)·â [N]
  double y = 0.0;             ///< y/(m·g) [-]
  double h = 0.0;             ///< cos α [-]
};

/// Rolling-resistance coefficient by RLS on screened stretches (see file comment).
class RlsF final : public Estimator {
 public:
  /// Sees every sample as it goes into the RLS.
  using SampleObserver = std::function<void(const RlsFSample&)>;

  /// An estimator called `name` for `vehicle` (validated) reading a bus that carries `signals`
  /// (InputError without the wheel speed, the percent torque or the gear), with `options` (validated).
  RlsF(std::string name, const NominalVehicle& vehicle, const SignalSet& signals, const RlsFOptions& options);

  /// Reads the bus at t_s; on a new wheel-speed frame screens the interval and updates f̂.
  void update(double t_s, const SignalSnapshot& signals) override;
  /// Current f̂ (mass and grade NaN, not valid).
  Estimate estimate() const override { return estimate_; }
  /// Instance name.
  const std::string& name() const override { return name_; }
  /// Counters and the last sample's internals.
  const RlsFDiagnostics& diagnostics() const { return diagnostics_; }
  /// The options it was built with (defaults resolved).
  const RlsFOptions& options() const { return options_; }
  /// Calls `observer` with every sample before it updates the RLS (empty: none).
  void set_sample_observer(SampleObserver observer) { observer_ = std::move(observer); }

 private:
  using Rls = MultiForgettingRls<1>;
  using Sample = RlsFSample;
  static Rls::Options rls_options(const RlsFOptions& options);
  void read_discrete(const SignalSnapshot& signals);
  void read_torque(const SignalSnapshot& signals);
  void read_gnss(const SignalSnapshot& signals);
  void on_wheel_speed(double t_s, double v, const SignalSnapshot& signals);
  void on_heading_chord();
  void commit(const Sample& s);
  void restart_chain();
  void empty_container();
  void feed(const Sample& s);
  int valid_gear(double value) const;

  std::string name_;
  RlsFOptions options_;
  NominalVehicle vehicle_;
  double air_coeff_;          // ½·ρ·C_dA [kg/m]
  double weight_n_;           // m·g [N]
  double reference_torque_nm_;
  // the signals it reads, by their index in the bus's set (SignalSet::kAbsent: not carried)
  std::size_t speed_, torque_, friction_, reference_, gear_, clutch_, brake_, engaged_;
  std::size_t gnss_speed_, latitude_, longitude_, accel_;
  bool heading_on_bus_;       // the bus carries GNSS latitude and longitude
  std::uint64_t n_speed_ = 0, n_torque_ = 0, n_reference_ = 0, n_gear_ = 0, n_clutch_ = 0, n_brake_ = 0;
  std::uint64_t n_engaged_ = 0, n_gnss_speed_ = 0, n_latitude_ = 0;

  // discrete state; unknown counts as "not driving"
  double gear_value_ = 0.0;
  bool gear_changed_ = true;     // within the current interval
  bool clutch_pressed_ = true;
  bool brake_pressed_ = true;
  bool disengaged_ = true;
  bool pressed_in_interval_ = true;  // a clutch, brake or disengagement within the interval
  // torque over the current interval
  double torque_sum_nm_ = 0.0;
  int torque_frames_ = 0;
  bool torque_clean_ = false;
  // speed chain
  bool have_speed_ = false;
  double speed_t_s_ = 0.0;
  double speed_mps_ = 0.0;
  double gnss_speed_mps_ = 0.0;
  bool gnss_speed_pending_ = false;
  // heading from GNSS chords
  bool have_anchor_ = false;
  double anchor_lat_deg_ = 0.0, anchor_lon_deg_ = 0.0;
  double heading_rad_ = 0.0;
  bool have_reference_heading_ = false;
  double reference_heading_rad_ = 0.0;

  SpeedFusionFilter filter_;
  Rls rls_;
  std::deque<Sample> pending_;    // screened samples awaiting the GNSS chord that covers them
  std::deque<Sample> container_;  // the stretch's samples until it spans settle_s
  bool stretch_active_ = false;
  Estimate estimate_;
  RlsFDiagnostics diagnostics_;
  SampleObserver observer_;
};

}  // namespace wb
