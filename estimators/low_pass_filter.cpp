#include "estimators/low_pass_filter.hpp"

#include <cmath>
#include <complex>
#include <string>

#include "core/error.hpp"
#include "core/units.hpp"

namespace wb {

LowPassFilter::LowPassFilter(double cutoff_hz, double sample_period_s)
    : cutoff_hz_(cutoff_hz), sample_period_s_(sample_period_s) {
  require_input(std::isfinite(sample_period_s) && sample_period_s > 0.0,
           "low-pass filter: sample_period_s = " + std::to_string(sample_period_s) + " must be > 0");
  const double nyquist_hz = 0.5 / sample_period_s;
  require_input(std::isfinite(cutoff_hz) && cutoff_hz > 0.0 && cutoff_hz < nyquist_hz,
           "low-pass filter: cutoff_hz = " + std::to_string(cutoff_hz) + " must be in (0, " +
               std::to_string(nyquist_hz) + ") Hz (Nyquist of the sample period)");
  const double k = std::tan(kPi * cutoff_hz * sample_period_s);
  const double k2 = k * k;
  const double n = 1.0 / (1.0 + std::sqrt(2.0) * k + k2);
  b0_ = k2 * n;
  b1_ = 2.0 * b0_;
  b2_ = b0_;
  a1_ = 2.0 * (k2 - 1.0) * n;
  a2_ = (1.0 - std::sqrt(2.0) * k + k2) * n;
}

void LowPassFilter::reset(double value) {
  x1_ = x2_ = y1_ = y2_ = value;
  initialized_ = true;
}

double LowPassFilter::calc_magnitude(double f_hz) const {
  const std::complex<double> z_inv = std::polar(1.0, -2.0 * kPi * f_hz * sample_period_s_);
  const std::complex<double> num = b0_ + z_inv * (b1_ + z_inv * b2_);
  const std::complex<double> den = 1.0 + z_inv * (a1_ + z_inv * a2_);
  return std::abs(num / den);
}

}  // namespace wb
