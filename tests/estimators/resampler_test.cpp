#include "estimators/resampler.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"

using wb::Resampler;

TEST_CASE("Resampler: construction and invalid parameters", "[resampler]") {
  const Resampler r(/* max_gap_s = */ 0.25);
  CHECK(r.size() == 0);
  CHECK(std::isnan(r.interpolate(0.0)));
  CHECK(std::isnan(r.hold(0.0)));
  CHECK(std::isnan(r.newest_t_s()));
  CHECK_THROWS_AS(Resampler(0.0), wb::InputError);
  CHECK_THROWS_AS(Resampler(std::nan("")), wb::InputError);
  CHECK_THROWS_AS(Resampler(0.1, 1), wb::InputError);
}

TEST_CASE("Resampler: a ramp sampled at 10 Hz is exact on the 100 Hz grid", "[resampler]") {
  // x(t) = 3 + 2·t is linear, so linear interpolation reproduces it to rounding at every instant
  // between samples, wherever the 10 Hz frames fall (here at a phase of 37 ms).
  Resampler r(0.25);
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.037 + 0.1 * i;
    r.push(t, 3.0 + 2.0 * t);
  }
  for (int k = 4; k <= 203; ++k) {
    const double t = 0.01 * k;
    CHECK(r.interpolate(t) == Approx(3.0 + 2.0 * t).margin(1e-12));
  }
  CHECK(std::isnan(r.interpolate(0.02)));   // before the first sample
  CHECK(std::isnan(r.interpolate(2.05)));   // after the newest: not known yet
  CHECK(r.interpolate(2.037) == Approx(3.0 + 2.0 * 2.037));  // at the newest
  CHECK(r.newest_t_s() == Approx(2.037));
}

TEST_CASE("Resampler: hold, gaps and NaN samples", "[resampler]") {
  Resampler r(0.25);
  r.push(0.0, 1.0);
  r.push(0.1, 2.0);
  r.push(0.6, 5.0);  // 0.5 s after the one before: a hole
  CHECK(r.interpolate(0.05) == Approx(1.5));
  CHECK(std::isnan(r.interpolate(0.3)));
  CHECK(r.hold(0.05) == 1.0);
  CHECK(r.hold(0.3) == 2.0);           // 0.2 s old: still held
  CHECK(std::isnan(r.hold(0.4)));      // 0.3 s old: too old
  CHECK(r.hold(0.7) == 5.0);
  r.push(0.7, std::nan(""));           // not available
  CHECK(std::isnan(r.interpolate(0.65)));
  CHECK(std::isnan(r.hold(0.7)));
  r.push(0.5, 9.0);                    // out of order: ignored
  CHECK(r.newest_t_s() == Approx(0.7));
  r.push(0.7, 6.0);                    // the same time: replaces
  CHECK(r.interpolate(0.65) == Approx(5.5));
  r.clear();
  CHECK(std::isnan(r.hold(0.7)));
}

TEST_CASE("Resampler: keeps only its capacity", "[resampler]") {
  Resampler r(1.0, /* capacity = */ 4);
  for (int i = 0; i < 10; ++i) r.push(i * 0.1, i);
  CHECK(r.size() == 4);
  CHECK(std::isnan(r.interpolate(0.55)));  // dropped
  CHECK(r.interpolate(0.75) == Approx(7.5));
}
