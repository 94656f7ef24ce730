#pragma once
/// @file
/// The measurement model of the thesis's mass-only estimators (rls, rls_ff, gd; [Shuttle 2024]
/// §3.1–3.4): the grade is measured first, kinematically, from the accelerometer and the speed
/// derivative (eq. 3.3), and the mass is then the one unknown of a linear regression.
///
/// @system KinematicGradeRegression
///   inputs (SignalSnapshot, SI): everything LongitudinalRegression reads (wheel_speed v [m/s],
///            motor_torque [N·m] or the J1939 percent torques, current_gear, brake_switch,
///            clutch_switch) and longitudinal_accel f [m/s²], the brake ECU's specific force along
///            the body, f = v̇ + g·sin θ (eq. 3.2). Any may be NaN or never received.
///   output  one KinematicSample per longitudinal_accel frame, paired with the regression sample
///            that closes next (within 2.5 speed periods)
///   state   the LongitudinalRegression (its filters and gate), the accelerometer's pre-filter, the
///            pending accelerometer frame
///   parameters  Options below; NominalVehicle (C_r, C_dA, ρ, r_w, ratios, efficiencies, inertias)
///
/// Model (eq. 2.1–2.5, 3.2–3.4 with the errata below):
///   (m + m_rot)·v̇ = F_t − F_aero − m·g·(f_r(v)·cos θ + sin θ),   f = v̇ + g·sin θ
///   ⇔  y = m·φ   with   y = F_t − F_aero − m_rot·a   [N],   φ = f + f_r(v)·g·cos θ̂   [m/s²]
///   sin θ̂ = (f − a)/g   (eq. 3.3: the kinematic grade),   f_r(v) = C_r·(1 + k_v·v_kmh)   (eq. 2.3)
/// with a = H[Δv/Δt] and F_t − F_aero = H[ū] from LongitudinalRegression (interval means, 2nd-order
/// Butterworth H at filter_cutoff_hz; the thesis's 4 Hz, §3.7) and f = H_f[f_k], the same design
/// for the accelerometer's own period (the thesis filters both, §4 items 2–5).
///
/// Errata followed (the extraction's §3.1, §2.1): eq. 3.5 as printed, T = F·G·r_w, is wrong; the
/// force is F_t = T·G·η/r_w (η → 1/η when the torque is negative), as LongitudinalRegression
/// computes it. Eq. 3.6 places c_torque = r_w/(G·η) inside the sum so that its inertial and grade
/// terms mix N and N·m; read with c multiplying the whole force sum (the extraction's reading A),
/// the torque form is c·y = m·c·φ, and its speed-derived acceleration cancels: the inertial and
/// grade terms together are m·f, the specific force the accelerometer measures. This class works
/// in the force form (c divided out); the estimators convert the thesis's torque-form gains with
/// c² (c of the highest gear; the shuttle's single reduction). F_roll (eq. 2.2) depends on m, so it
/// is in φ, not among the known terms; the thesis's rotating inertia, which it leaves out, is the
/// nominal m_rot·a in y.
///
/// Time alignment: the accelerometer frame at t_f is paired with the speed interval that closes
/// next, t_k ∈ [t_f, t_f + T_v); the two filters, designed for different periods, differ in delay
/// (2nd-order Butterworth, DC group delay √2/ω_a with the pre-warped ω_a: 23 ms at 4 Hz and 0.1 s,
/// 55 ms at 4 Hz and 0.02 s). A lead δ of f over the force side puts m·ḟ·δ into the equation
/// error; its projection on φ telescopes (Σ f·ḟ ≈ Δ(f²)/2 over a gated stretch), so the mass is
/// first-order free of it, while the kinematic grade carries δ·ḟ/g during jerks.
///
/// Gate: the regression sample's (LongitudinalRegression, with the thesis's defaults: above
/// min_speed 40 km/h, brake switch off, [Shuttle 2024] §3.6). An accelerometer frame that is NaN,
/// or comes more than 2.5 of its periods after the one before, restarts its filter.

#include <cstdint>

#include "core/signal_snapshot.hpp"
#include "estimators/longitudinal_regression.hpp"
#include "estimators/low_pass_filter.hpp"
#include "estimators/nominal_vehicle.hpp"

namespace wb {

/// One sample of the kinematic-grade mass regression (see file comment).
struct KinematicSample {
  double t_s = 0.0;                  ///< time of the accelerometer frame [s]
  double speed_mps = 0.0;            ///< wheel speed of the paired speed frame [m/s]
  double specific_force_mps2 = 0.0;  ///< H_f[f]: filtered accelerometer reading [m/s²]
  double accel_mps2 = 0.0;           ///< a = H[Δv/Δt]: filtered speed derivative [m/s²]
  double grade_rad = 0.0;            ///< θ̂ = asin((f − a)/g), the kinematic grade [rad] (eq. 3.3)
  double regressor_mps2 = 0.0;       ///< φ = f + f_r(v)·g·cos θ̂ [m/s²]
  double output_n = 0.0;             ///< y = H[ū] − m_rot·a [N]
  bool accept = false;               ///< the gate lets this sample update the mass
};

/// Bus signals → kinematic grade and the mass regression (see file comment).
class KinematicGradeRegression {
 public:
  /// Pre-filters, gate, rolling-resistance model.
  struct Options {
    /// The speed/torque side: filter cut-off (used for the accelerometer too), speed period, gate.
    LongitudinalRegression::Options regression = thesis_regression();
    double accel_period_s = 0.1;  ///< period the accelerometer's filter is designed for [s] ([Shuttle 2024] Table 2.4)
    /// k_v of f_r = C_r·(1 + k_v·v_kmh) [1/(km/h)]: eq. 2.3's 1/160
    double rolling_resistance_per_kmh = 1.0 / 160.0;
    /// Throws InputError naming the first invalid setting.
    void validate() const;
    /// The thesis's pre-filter and gate: 4 Hz, 20 ms wheel speed (the shuttle's), above 40 km/h, no
    /// settle time (updates start as the speed passes 40 km/h).
    static LongitudinalRegression::Options thesis_regression();
  };

  /// A model of `vehicle` (validated) with `options` (validated), reading a bus that carries
  /// `signals`; InputError when it lacks longitudinal_accel or a signal LongitudinalRegression needs.
  KinematicGradeRegression(const NominalVehicle& vehicle, const SignalSet& signals, const Options& options);

  /// Reads the snapshot at tick t_s. Returns true when a paired sample was produced (sample()
  /// holds it; sample().accept says whether it may update the mass). Allocation-free.
  bool update(double t_s, const SignalSnapshot& signals);
  /// The last sample produced.
  const KinematicSample& sample() const { return sample_; }
  /// The options it was built with.
  const Options& options() const { return options_; }
  /// Accelerometer frames that were NaN or came after a gap (its filter restarted).
  std::uint64_t accel_restarts() const { return accel_restarts_; }
  /// True when a sample was produced within 2.5 accelerometer periods before t_s (the kinematic
  /// grade is current).
  bool fresh(double t_s) const;
  /// c² = (r_w/(i·η))² of the highest gear (the shuttle's single reduction) [m²]: a gain of the
  /// thesis's torque form (eq. 3.6–3.13, regressor c·φ, output c·y) times c² is the force form's.
  static double torque_form_scale(const NominalVehicle& vehicle);

 private:
  void on_accel(double t_s, double f);
  void pair(const RegressionSample& s);

  Options options_;
  double rolling_resistance_;
  LongitudinalRegression regression_;
  std::size_t accel_;
  LowPassFilter accel_filter_;
  std::uint64_t n_accel_ = 0;
  bool have_accel_ = false;
  double accel_t_s_ = 0.0;
  bool produced_ = false;     // a sample was ever produced
  bool pending_ = false;      // a filtered accelerometer frame waits for its speed interval
  double pending_f_ = 0.0;
  double pending_t_s_ = 0.0;
  KinematicSample sample_;
  std::uint64_t accel_restarts_ = 0;
};

}  // namespace wb
