#include "estimators/low_pass_filter.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "core/units.hpp"

using wb::LowPassFilter;

TEST_CASE("LowPassFilter: construction and defaults", "[low_pass_filter]") {
  const LowPassFilter f(/* cutoff_hz = */ 1.0, /* sample_period_s = */ 0.1);
  CHECK(f.cutoff_hz() == 1.0);
  CHECK(f.sample_period_s() == 0.1);
  CHECK_FALSE(f.initialized());
  CHECK(std::isnan(f.output()));
}

TEST_CASE("LowPassFilter: invalid parameters throw", "[low_pass_filter]") {
  CHECK_THROWS_AS(LowPassFilter(0.0, 0.1), wb::InputError);
  CHECK_THROWS_AS(LowPassFilter(-1.0, 0.1), wb::InputError);
  CHECK_THROWS_AS(LowPassFilter(5.0, 0.1), wb::InputError);  // at Nyquist
  CHECK_THROWS_AS(LowPassFilter(1.0, 0.0), wb::InputError);
  CHECK_THROWS_AS(LowPassFilter(std::nan(""), 0.1), wb::InputError);
}

TEST_CASE("LowPassFilter: DC gain is 1", "[low_pass_filter]") {
  LowPassFilter f(1.0, 0.1);
  f.reset(0.0);
  double y = 0.0;
  for (int k = 0; k < 200; ++k) y = f.step(3.25);
  CHECK(y == Approx(3.25).epsilon(1e-12));
  CHECK(f.calc_magnitude(0.0) == Approx(1.0).epsilon(1e-12));
  // An uninitialised filter starts in the steady state of its first input: no transient at all.
  LowPassFilter g(1.0, 0.1);
  CHECK(g.step(-7.5) == -7.5);
  CHECK(g.step(-7.5) == Approx(-7.5).epsilon(1e-15));
}

TEST_CASE("LowPassFilter: -3 dB at the cut-off", "[low_pass_filter]") {
  for (const double fc : {0.5, 1.0, 2.0}) {
    const double period = 0.1;
    LowPassFilter f(fc, period);
    CHECK(f.calc_magnitude(fc) == Approx(1.0 / std::sqrt(2.0)).epsilon(1e-12));
    // Drive a unit sine at f_c, let it settle, then fit amplitude over whole periods by correlation.
    f.reset(0.0);
    const double w = 2.0 * wb::kPi * fc;
    const int settle = 200, n = static_cast<int>(std::lround(20.0 / (fc * period)));  // 20 periods
    double s = 0.0, c = 0.0;
    for (int k = 0; k < settle + n; ++k) {
      const double t = k * period;
      const double y = f.step(std::sin(w * t));
      if (k >= settle) {
        s += y * std::sin(w * t);
        c += y * std::cos(w * t);
      }
    }
    const double amplitude = 2.0 * std::hypot(s, c) / n;
    INFO("fc = " << fc << " Hz, amplitude = " << amplitude);
    CHECK(std::abs(amplitude - 1.0 / std::sqrt(2.0)) < 0.01 / std::sqrt(2.0));
  }
}

TEST_CASE("LowPassFilter: step response settles", "[low_pass_filter]") {
  // 2nd-order Butterworth: overshoot 4.3 %, envelope exp(-ζ·ω_c·t) with ζ = 1/√2.
  LowPassFilter f(1.0, 0.1);
  f.reset(0.0);
  double peak = 0.0, y = 0.0;
  for (int k = 0; k < 30; ++k) {
    y = f.step(1.0);
    peak = std::max(peak, y);
  }
  CHECK(peak < 1.05);
  CHECK(peak > 1.0);
  // after 3 s: envelope exp(-0.707·2π·3) ≈ 1.6e-6 (times an O(1) constant)
  CHECK(std::abs(y - 1.0) < 1e-4);
  // a clear()ed filter restarts without the old state
  f.clear();
  CHECK(f.step(5.0) == 5.0);
}
