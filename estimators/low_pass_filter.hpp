#pragma once
/// @file
/// A causal second-order Butterworth low-pass filter, discretised by the bilinear transform with the
/// cut-off pre-warped, so the discrete filter is exactly −3 dB at f_c.
///
/// @system LowPassFilter
///   input  x_k   one sample per call, any unit (the output has the same unit)
///   output y_k   filtered sample
///   state  x_{k−1}, x_{k−2}, y_{k−1}, y_{k−2}  (direct form I)
///   parameters  f_c [Hz], T [s] (sample period the coefficients are designed for)
///   y_k = b0·x_k + b1·x_{k−1} + b2·x_{k−2} − a1·y_{k−1} − a2·y_{k−2},
///   with K = tan(π·f_c·T), n = 1/(1 + √2·K + K²): b0 = b2 = K²·n, b1 = 2·b0,
///   a1 = 2·(K² − 1)·n, a2 = (1 − √2·K + K²)·n  (bilinear transform of ω_c²/(s² + √2·ω_c·s + ω_c²)).
///
/// DC gain is exactly 1 (b0 + b1 + b2 = 1 + a1 + a2), so a constant passes unchanged; that is what
/// lets an estimator filter both sides of a linear regression with it and keep the regression exact.
/// Direct form I keeps this true sample by sample even right after reset().

#include <limits>

namespace wb {

/// Second-order Butterworth low-pass, bilinear transform with pre-warping (see file comment).
class LowPassFilter {
 public:
  /// A filter with cut-off `cutoff_hz` for samples `sample_period_s` apart. Throws InputError
  /// unless 0 < cutoff_hz < 0.5/sample_period_s (Nyquist) and sample_period_s > 0.
  LowPassFilter(double cutoff_hz, double sample_period_s);

  /// Filters one sample and returns the output. An uninitialised filter (new or clear()ed) first
  /// resets itself to the steady state at `x`, so it starts without a transient.
  double step(double x) {
    if (!initialized_) reset(x);
    const double y = b0_ * x + b1_ * x1_ + b2_ * x2_ - a1_ * y1_ - a2_ * y2_;
    x2_ = x1_;
    x1_ = x;
    y2_ = y1_;
    y1_ = y;
    return y;
  }
  /// Puts the filter in the steady state of a constant input `value` (output = value).
  void reset(double value);
  /// Forgets the state; the next step() initialises it.
  void clear() { initialized_ = false; }
  /// True once the filter holds a state (after step() or reset()).
  bool initialized() const { return initialized_; }
  /// The last output (NaN before the first step()).
  double output() const { return initialized_ ? y1_ : kNaN; }
  /// Cut-off frequency [Hz].
  double cutoff_hz() const { return cutoff_hz_; }
  /// Sample period the coefficients are designed for [s].
  double sample_period_s() const { return sample_period_s_; }
  /// Magnitude of the discrete frequency response |H(e^{j·2π·f·T})| at `f_hz` [-].
  double calc_magnitude(double f_hz) const;

 private:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double cutoff_hz_;
  double sample_period_s_;
  double b0_ = 0.0, b1_ = 0.0, b2_ = 0.0, a1_ = 0.0, a2_ = 0.0;
  double x1_ = 0.0, x2_ = 0.0, y1_ = 0.0, y2_ = 0.0;
  bool initialized_ = false;
};

}  // namespace wb
