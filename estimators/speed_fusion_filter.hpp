#pragma once
/// @file
/// The three-state Kalman filter of [Jia 2023] §3 (eqs. 9–13) that smooths the longitudinal
/// acceleration by fusing an accelerometer with measured speeds.
///
/// The process and measurement models below, on the shared Kalman filter core
/// (estimators/kalman_filter.hpp): the filter's own code is only its F, B, Q and the scalar
/// measurements.
///
/// @system SpeedFusionFilter
///   inputs   u_k: the accelerometer's longitudinal acceleration [m/s²] (optional: a filter fed
///            without one models the acceleration as a random walk); measurements of position p [m],
///            speed v [m/s] and acceleration a [m/s²], each when it arrives
///   outputs  x̂ = [p̂, v̂, â] (indices kPosition, kSpeed, kAccel), P (3×3: m², (m/s)², (m/s²)² diagonal)
///   state    x̂, P
///   parameters  Options: Q (per prediction step), R (per measurement), P0
///
/// Prediction (eq. 9, 11), step Δt:
///   x̂⁻ = F·x̂ + B·u,   P⁻ = F·P·Fᵀ + Q
///   F = [[1, Δt, ½Δt²], [0, 1, Δt], [0, 0, f33]],  B = [0, 0, 1]ᵀ
///   with an accelerometer f33 = 0 (the seed's F: the predicted acceleration is the sample u);
///   without one f33 = 1 and u = 0 (a random walk) with its own Q33 = q_accel_random_walk. Why: with
///   f33 = 0 and no input the prediction would pull â towards zero by about R33/(Q33 + R33) ≈ 29 % at
///   every update (a bias, not a smoothing); and the seed's Q33 = 0.5 on a random walk would not
///   smooth at all (â ≈ the differenced speed).
///   q_accel_random_walk = 0.01 (m/s²)² per 0.1 s step (derived, not in the seed): on a speed with
///   the baseline noise σ = 0.02 m/s at 10 Hz, with R as below, â has σ ≈ 0.04 m/s² (0.2 with 0.5)
///   and follows a 0.05 Hz swing of ±0.2 m/s² to 0.016 m/s² RMS (0.05 with 0.001): the noise is a
///   tenth of the screening threshold a_th = 0.4 m/s², the lag costs Δf ≈ δ·Δa/g ≈ 0.002.
/// Update (eq. 12, 13), H = I in the seed with diagonal R = 0.2·I: applied here as one scalar update
/// per measured component, which is the same for a diagonal R and lets each measurement come on its
/// own (CCVS1 speed at 10 Hz, GNSS speed at 1 Hz, no position on the tracked vehicle's bus):
///   K = P⁻·e_i/(P⁻_ii + r_i),  x̂ = x̂⁻ + K·(z_i − x̂⁻_i),  P = (I − K·e_iᵀ)·P⁻·(I − K·e_iᵀ)ᵀ + r_i·K·Kᵀ
/// (the Joseph form: P stays symmetric positive semi-definite in floating point).
/// Defaults: R = diag(0.2, 0.2, 0.2), P0 = diag(0.1, 0.1, 0.1) as printed; Q = diag(0, 0, 0.5), the
/// extraction's reading of the garbled printed Q (the only one with non-zero process noise on a).
/// The seed gives no Δt; Q is per prediction step as printed (10 Hz here, CCVS1's period).

#include <Eigen/Core>

#include "estimators/kalman_filter.hpp"

namespace wb {

/// The three-state position/speed/acceleration Kalman filter of [Jia 2023] (see file comment).
class SpeedFusionFilter {
 public:
  static constexpr int kPosition = 0;  ///< p [m]
  static constexpr int kSpeed = 1;     ///< v [m/s]
  static constexpr int kAccel = 2;     ///< a [m/s²]
  static constexpr int kSize = 3;      ///< number of states
  /// The state vector x̂ = [p, v, a].
  using Vector = Eigen::Matrix<double, kSize, 1>;
  /// Its covariance.
  using Matrix = Eigen::Matrix<double, kSize, kSize>;

  /// Noise settings, SI. Defaults: [Jia 2023] §3 (see file comment).
  struct Options {
    Vector q = Vector(0.0, 0.0, 0.5);   ///< process noise variance per prediction step [m², (m/s)², (m/s²)²]
    Vector r = Vector(0.2, 0.2, 0.2);   ///< measurement noise variance of p, v, a [m², (m/s)², (m/s²)²]
    Vector p0 = Vector(0.1, 0.1, 0.1);  ///< initial covariance diagonal [m², (m/s)², (m/s²)²]
    double q_accel_random_walk = 0.01;  ///< Q33 per step without an accelerometer [(m/s²)²] (see file comment)
    /// Throws InputError naming the first entry that is NaN, negative (q) or not positive (r, p0).
    void validate() const;
  };

  /// A filter with `options` (validated), not yet initialised.
  explicit SpeedFusionFilter(const Options& options);

  /// Starts at p = 0, v = speed_mps, a = accel_mps2 with P = diag(p0).
  void reset(double speed_mps, double accel_mps2);
  /// Forgets the state; initialised() is false until the next reset().
  void clear() { initialised_ = false; }
  /// True after reset().
  bool initialised() const { return initialised_; }

  /// Prediction over dt_s > 0 with the accelerometer sample `accel_input_mps2` (the seed's F, f33 = 0).
  /// A non-finite input is not used: the step is the random-walk prediction instead.
  void predict(double dt_s, double accel_input_mps2);
  /// Prediction over dt_s > 0 without an accelerometer (random-walk acceleration, f33 = 1, Q33 =
  /// q_accel_random_walk).
  void predict(double dt_s);

  /// Scalar update of state `index` with measurement z and variance r > 0. A non-finite z (or a
  /// filter not initialised) changes nothing and returns false.
  bool update(int index, double z, double r);
  /// Update of the position with the configured variance r_p.
  bool update_position(double p_m) { return update(kPosition, p_m, options_.r(kPosition)); }
  /// Update of the speed with the configured variance r_v.
  bool update_speed(double v_mps) { return update(kSpeed, v_mps, options_.r(kSpeed)); }
  /// Update of the acceleration with the configured variance r_a.
  bool update_accel(double a_mps2) { return update(kAccel, a_mps2, options_.r(kAccel)); }

  /// Current state x̂.
  const Vector& state() const { return filter_.x(); }
  /// Current covariance P.
  const Matrix& covariance() const { return filter_.p(); }
  /// v̂ [m/s].
  double speed() const { return filter_.x()(kSpeed); }
  /// â [m/s²].
  double accel() const { return filter_.x()(kAccel); }
  /// The options it was built with.
  const Options& options() const { return options_; }

 private:
  void predict_with(double dt_s, double f33, double u, double q_accel);

  Options options_;
  KalmanFilter<kSize> filter_{Vector::Zero(), Matrix::Identity()};
  bool initialised_ = false;
};

}  // namespace wb
