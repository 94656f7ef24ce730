#include "estimators/line_fit.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using wb::LineFit;

TEST_CASE("LineFit: empty, one point, no spread", "[line_fit]") {
  LineFit f;
  CHECK(f.count() == 0);
  CHECK(std::isnan(f.slope()));
  f.add(1.0, 2.0);
  CHECK(std::isnan(f.slope()));
  f.add(1.0, 5.0);  // no spread in x
  CHECK(std::isnan(f.slope()));
  CHECK(std::isnan(f.intercept()));
  f.add(std::nan(""), 1.0);  // ignored
  CHECK(f.count() == 2);
}

TEST_CASE("LineFit: two points give the line through them", "[line_fit]") {
  // Ritzén's gear-shift event: A = (0.8 rad/s², 15 200 N·m), B = (−0.1 rad/s², −400 N·m).
  LineFit f;
  f.add(0.8, 15200.0);
  f.add(-0.1, -400.0);
  const double k = (15200.0 + 400.0) / 0.9;
  CHECK(f.slope() == Approx(k).epsilon(1e-13));
  CHECK(f.intercept() == Approx(15200.0 - k * 0.8).epsilon(1e-12));
  CHECK(std::isnan(f.slope_variance()));
}

TEST_CASE("LineFit: least squares against the normal equations", "[line_fit]") {
  // y = 7000·x + 900 plus a residual orthogonal to [1, x] (±1 alternating on x = 1..6 symmetric
  // pairs): the LS line is exactly the generating one, and var(k) = Σr²/((n − 2)·S_xx).
  const double xs[] = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  const double rs[] = {1.0, -1.0, -1.0, 1.0, 1.0, -1.0};  // Σr = 0, Σr·x = 1 − 2 − 3 + 4 + 5 − 6 = −1
  // Make r orthogonal to x: subtract its projection (closed form).
  double sx = 0, srx = 0, sxx = 0;
  for (int i = 0; i < 6; ++i) sx += xs[i];
  const double mx = sx / 6.0;
  for (int i = 0; i < 6; ++i) {
    srx += rs[i] * (xs[i] - mx);
    sxx += (xs[i] - mx) * (xs[i] - mx);
  }
  LineFit f;
  double ss = 0.0;
  for (int i = 0; i < 6; ++i) {
    const double r = rs[i] - srx / sxx * (xs[i] - mx);  // still Σr = 0
    ss += r * r;
    f.add(xs[i], 7000.0 * xs[i] + 900.0 + r);
  }
  CHECK(f.slope() == Approx(7000.0).epsilon(1e-12));
  CHECK(f.intercept() == Approx(900.0).epsilon(1e-10));
  CHECK(f.sxx() == Approx(17.5));
  CHECK(f.slope_variance() == Approx(ss / (4.0 * 17.5)).epsilon(1e-6));  // Σr² is small: cancellation
  // A large common offset in x costs no precision (Welford's centred sums).
  LineFit g;
  for (int i = 0; i < 6; ++i) g.add(1e6 + xs[i], 2.0 * xs[i]);
  CHECK(g.slope() == Approx(2.0).epsilon(1e-9));
}
